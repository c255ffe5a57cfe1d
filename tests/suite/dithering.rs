//! Stage 2 (dithering) tests: density exactness on a ramp, counts, boundary and holes,
//! determinism, count modes, bad input and cancellation.

use decayfab::dithering::{dither, voronoi_cell_areas, CountMode, DitherOptions, MeshKind, Method, Stipple, MAX_POINTS};
use decayfab::mapping::{MaterialDensity, StrandFamilies};
use decayfab::shape::TargetShape;
use decayfab::{DVec2, Error, Progress};
use std::sync::Arc;

fn ramp(s_min: f64, s_max: f64) -> MaterialDensity {
    MaterialDensity::new(Arc::new(|p: DVec2| p.x / 150.0), s_min, s_max, StrandFamilies::Two).unwrap()
}

fn run(shape: &TargetShape, m: &MaterialDensity, o: &DitherOptions) -> Stipple {
    dither(shape, m, o, &mut Progress::none()).unwrap()
}

/// Least-squares slope b of log(measured n) on log(target n), over x-bins of interior points
/// (≥ 3 local spacings from the boundary). Measured n per bin = points / Σ Voronoi cell areas.
fn fit_exponent(st: &Stipple) -> f64 {
    let shape = st.density.shape();
    let areas = voronoi_cell_areas(&st.points);
    let bins = 10;
    let mut acc = vec![(0usize, 0.0f64, 0.0f64); bins];
    let bb = shape.bbox();
    for (p, a) in st.points.iter().zip(&areas) {
        let Some(a) = a else { continue };
        if -shape.signed_distance(*p) < 3.0 * st.density.spacing(*p) {
            continue;
        }
        let b = (((p.x - bb.min.x) / bb.size().x * bins as f64) as usize).min(bins - 1);
        acc[b].0 += 1;
        acc[b].1 += a;
        acc[b].2 += st.density.point_density(*p);
    }
    let pts: Vec<(f64, f64)> = acc.iter().filter(|b| b.0 >= 20).map(|&(c, a, t)| ((t / c as f64).ln(), (c as f64 / a).ln())).collect();
    assert!(pts.len() >= 5, "too few populated bins: {}", pts.len());
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

fn square() -> TargetShape {
    TargetShape::square(150.0).unwrap()
}

fn exponent_for(method: Method, count: usize) -> (f64, Stipple) {
    let o = DitherOptions::default().method(method).count(CountMode::Count(count)).seed(7);
    let st = run(&square(), &ramp(1.0, 3.0), &o);
    let b = fit_exponent(&st);
    eprintln!("{method:?}: exponent b = {b:.4}, count {} (asked {}), iterations {}", st.achieved_count, st.requested_count, st.iterations);
    (b, st)
}

#[test]
fn lbg_is_density_exact_on_a_ramp() {
    let (b, st) = exponent_for(Method::Lbg, 4000);
    assert!((b - 1.0).abs() <= 0.05, "LBG exponent {b}");
    assert!(st.converged, "LBG did not converge in {} iterations", st.iterations);
}

#[test]
fn poisson_is_density_exact_on_a_ramp() {
    let (b, _) = exponent_for(Method::PoissonDisk, 4000);
    assert!((b - 1.0).abs() <= 0.05, "Poisson exponent {b}");
}

#[test]
fn lloyd_follows_the_square_law_on_a_ramp() {
    let (b, _) = exponent_for(Method::Lloyd, 3000);
    // Documented tolerance ±0.1 (measured 1.075 after 50 iterations: the CVT is not fully converged).
    assert!((b - 1.0).abs() <= 0.1, "Lloyd exponent {b}");
}

#[test]
fn floyd_steinberg_on_a_ramp() {
    let (b, _) = exponent_for(Method::FloydSteinberg, 4000);
    // Measured 1.001 (linear in grey); a baseline, so a looser bound than LBG.
    assert!((b - 1.0).abs() <= 0.03, "Floyd–Steinberg exponent {b}");
}

#[test]
fn counts_within_one_percent() {
    for method in [Method::Lbg, Method::PoissonDisk] {
        let o = DitherOptions::default().method(method).count(CountMode::Count(2500)).seed(3);
        let st = run(&square(), &ramp(1.0, 4.0), &o);
        let rel = (st.achieved_count as f64 / 2500.0 - 1.0).abs();
        eprintln!("{method:?}: Count(2500) achieved {} ({:.3}%)", st.achieved_count, rel * 100.0);
        assert!(rel <= 0.01, "{method:?}: {} points for 2500", st.achieved_count);
        assert_eq!(st.achieved_count, st.points.len());
    }
}

fn holed() -> TargetShape {
    let sq = |x: f64, y: f64, s: f64| vec![DVec2::new(x, y), DVec2::new(x + s, y), DVec2::new(x + s, y + s), DVec2::new(x, y + s)];
    let circle: Vec<DVec2> = (0..40)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 40.0;
            DVec2::new(100.0 + 20.0 * t.cos(), 50.0 + 20.0 * t.sin())
        })
        .collect();
    TargetShape::new(&sq(0.0, 0.0, 150.0), &[sq(20.0, 80.0, 40.0), circle]).unwrap()
}

#[test]
fn points_respect_holes_boundary_and_clearance() {
    let shape = holed();
    let m = ramp(1.5, 5.0);
    for method in [Method::Lbg, Method::Lloyd, Method::PoissonDisk, Method::FloydSteinberg] {
        for clearance in [0.0, 0.4] {
            let o = DitherOptions::default()
                .method(method)
                .count(CountMode::Count(1500))
                .boundary_clearance(clearance)
                .fs_jitter(0.5)
                .lloyd_iterations(10);
            let st = run(&shape, &m, &o);
            assert!(st.points.len() > 1000, "{method:?}: only {} points", st.points.len());
            let mut min_ratio = f64::INFINITY;
            for p in &st.points {
                assert!(shape.contains(*p), "{method:?}: point {p:?} outside the shape or in a hole");
                let d = -shape.signed_distance(*p);
                min_ratio = min_ratio.min(d / st.density.spacing(*p));
                assert!(d >= clearance * st.density.spacing(*p) * (1.0 - 1e-9), "{method:?}: point {p:?} at {d} mm from the boundary");
            }
            eprintln!("{method:?} clearance {clearance}: {} points, min distance/spacing {min_ratio:.3}", st.points.len());
        }
    }
}

#[test]
fn same_seed_same_points_different_seed_different_points() {
    let shape = holed();
    let m = ramp(1.5, 5.0);
    for method in [Method::Lbg, Method::Lloyd, Method::PoissonDisk, Method::FloydSteinberg] {
        let o = DitherOptions::default().method(method).count(CountMode::Count(800)).fs_jitter(0.5).lloyd_iterations(5).seed(11);
        let a = run(&shape, &m, &o);
        let b = run(&shape, &m, &o);
        let bits = |s: &Stipple| s.points.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits()]).collect::<Vec<u64>>();
        assert_eq!(bits(&a), bits(&b), "{method:?}: same seed gave different points");
        let c = run(&shape, &m, &o.clone().seed(12));
        assert_ne!(bits(&a), bits(&c), "{method:?}: different seeds gave the same points");
    }
}

#[test]
fn same_points_for_any_thread_count() {
    // Enough points that the parallel passes split into many pieces.
    let shape = holed();
    let m = ramp(1.5, 5.0);
    for method in [Method::Lbg, Method::Lloyd, Method::PoissonDisk] {
        let o = DitherOptions::default().method(method).count(CountMode::Count(20_000)).lloyd_iterations(3).seed(5);
        let bits = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let s = pool.install(|| run(&shape, &m, &o));
            s.points.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits()]).collect::<Vec<u64>>()
        };
        let one = bits(1);
        assert_eq!(one, bits(2), "{method:?}: 1 vs 2 threads");
        assert_eq!(one, bits(3), "{method:?}: 1 vs 3 threads");
    }
}

/// Midpoint quadrature on a fine grid, independent of the library's own.
fn integrate(shape: &TargetShape, f: impl Fn(DVec2) -> f64) -> f64 {
    let bb = shape.bbox();
    let k = 600;
    let h = bb.size() / k as f64;
    let mut s = 0.0;
    for j in 0..k {
        for i in 0..k {
            let p = bb.min + DVec2::new((i as f64 + 0.5) * h.x, (j as f64 + 0.5) * h.y);
            if shape.contains(p) {
                s += f(p);
            }
        }
    }
    s * h.x * h.y
}

#[test]
fn material_budget_and_from_spacing_counts() {
    let shape = holed();
    let m = ramp(2.0, 6.0);
    let budget = 15000.0;
    let o = DitherOptions::default().count(CountMode::MaterialBudget(budget)).mesh(MeshKind::Triangle);
    let st = run(&shape, &m, &o);
    let l_total = integrate(&shape, |p| st.density.length_density(p));
    let n_total = integrate(&shape, |p| st.density.point_density(p));
    eprintln!(
        "budget {budget}: ∫L = {l_total:.1}, implied count ∫n = {n_total:.1}, target {:.1}, achieved {}",
        st.target_count, st.achieved_count
    );
    assert!((l_total / budget - 1.0).abs() < 0.01, "∫L = {l_total} for budget {budget}");
    assert!((st.target_count / n_total - 1.0).abs() < 0.01);
    assert!((st.achieved_count as f64 / n_total - 1.0).abs() < 0.01);

    let o = DitherOptions::default();
    let st = run(&shape, &m, &o);
    let n_total = integrate(&shape, |p| m.length_density(p).powi(2) / 4.0);
    eprintln!("FromSpacing quad: ∫n = {n_total:.1}, achieved {}", st.achieved_count);
    assert!((st.achieved_count as f64 / n_total - 1.0).abs() < 0.01, "{} points for ∫n = {n_total}", st.achieved_count);
    // Poisson from spacing uses its calibrated c: the count follows ∫n up to boundary losses.
    let st = run(&shape, &m, &o.clone().method(Method::PoissonDisk));
    eprintln!("FromSpacing Poisson: ∫n = {n_total:.1}, achieved {}", st.achieved_count);
    assert!((st.achieved_count as f64 / n_total - 1.0).abs() < 0.1, "{} points for ∫n = {n_total}", st.achieved_count);
}

#[test]
fn mesh_kinds_scale_the_count() {
    let shape = square();
    let m = ramp(3.0, 6.0);
    let count = |mesh| run(&shape, &m, &DitherOptions::default().mesh(mesh).method(Method::FloydSteinberg)).target_count;
    let (q, t, h) = (count(MeshKind::Quad), count(MeshKind::Triangle), count(MeshKind::QuadMedial));
    assert!((t / q - 4.0 / (6.0 * 3f64.sqrt())).abs() < 1e-9);
    assert!((h / q - 0.5).abs() < 1e-9);
}

#[test]
fn bad_options_are_named_errors() {
    let shape = square();
    let m = ramp(1.0, 3.0);
    let err = |o: DitherOptions| dither(&shape, &m, &o, &mut Progress::none()).unwrap_err();
    let d = DitherOptions::default;
    assert!(matches!(err(d().boundary_clearance(f64::NAN)), Error::NonFinite { ref argument, .. } if argument == "boundary_clearance"));
    assert!(matches!(err(d().boundary_clearance(-0.1)), Error::OutOfRange { ref argument, .. } if argument == "boundary_clearance"));
    assert!(matches!(err(d().lbg_hysteresis(0.0)), Error::OutOfRange { ref argument, .. } if argument == "lbg_hysteresis"));
    assert!(matches!(err(d().lbg_hysteresis_step(-1.0)), Error::OutOfRange { ref argument, .. } if argument == "lbg_hysteresis_step"));
    assert!(matches!(err(d().lbg_max_iterations(0)), Error::OutOfRange { ref argument, .. } if argument == "lbg_max_iterations"));
    assert!(matches!(err(d().lloyd_iterations(0)), Error::OutOfRange { ref argument, .. } if argument == "lloyd_iterations"));
    assert!(matches!(err(d().poisson_attempts(0)), Error::OutOfRange { ref argument, .. } if argument == "poisson_attempts"));
    assert!(matches!(err(d().fs_pitch(Some(-1.0))), Error::InvalidArgument { ref argument, .. } if argument == "fs_pitch"));
    assert!(matches!(err(d().fs_jitter(2.0)), Error::OutOfRange { ref argument, .. } if argument == "fs_jitter"));
    assert!(matches!(err(d().count(CountMode::Count(0))), Error::OutOfRange { ref argument, .. } if argument == "count"));
    assert!(matches!(err(d().count(CountMode::Count(MAX_POINTS + 1))), Error::OutOfRange { ref argument, .. } if argument == "count"));
    assert!(
        matches!(err(d().count(CountMode::MaterialBudget(f64::NAN))), Error::NonFinite { ref argument, .. } if argument == "material_budget")
    );
    assert!(
        matches!(err(d().count(CountMode::MaterialBudget(-5.0))), Error::InvalidArgument { ref argument, .. } if argument == "material_budget")
    );
    // n(x) asking for more than MAX_POINTS: a 150 mm square at 0.01 mm spacing wants ~4.5e8 points.
    let dense = ramp(0.01, 0.02);
    let e = dither(&shape, &dense, &d(), &mut Progress::none()).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { ref argument, .. } if argument == "target point count"), "{e:?}");
    let e = dither(&shape, &m, &d().count(CountMode::MaterialBudget(1e9)), &mut Progress::none()).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { ref argument, .. } if argument == "target point count"), "{e:?}");
}

#[test]
fn cancel_stops_every_sampler() {
    let shape = square();
    let m = ramp(1.0, 3.0);
    for method in [Method::Lbg, Method::Lloyd, Method::PoissonDisk, Method::FloydSteinberg] {
        let mut calls = 0;
        let mut cb = |f: f64| {
            calls += 1;
            f <= 0.0
        };
        let o = DitherOptions::default().method(method).count(CountMode::Count(500));
        let r = dither(&shape, &m, &o, &mut Progress::new(&mut cb));
        assert_eq!(r.unwrap_err(), Error::Cancelled, "{method:?}");
        assert!(calls >= 2);
    }
}

#[test]
fn voronoi_areas_of_a_lattice() {
    let pts: Vec<DVec2> =
        (0..10).flat_map(|j| (0..10).map(move |i| DVec2::new(i as f64 * 2.0, j as f64 * 2.0 + 0.01 * i as f64))).collect();
    let a = voronoi_cell_areas(&pts);
    assert_eq!(a.len(), 100);
    assert!(a[0].is_none(), "hull cell must be unbounded");
    let inner = a[5 * 10 + 5].unwrap();
    assert!((inner - 4.0).abs() < 1e-6, "{inner}");
    assert_eq!(voronoi_cell_areas(&[DVec2::new(f64::NAN, 0.0)]), vec![None]);
}

/// Timing of LBG at 100k and 1M points. Run with
/// `cargo test --release --test dithering lbg_timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn lbg_timing() {
    for n in [100_000usize, 1_000_000] {
        let o = DitherOptions::default().count(CountMode::Count(n));
        let t = std::time::Instant::now();
        let st = run(&square(), &ramp(1.0, 3.0), &o);
        eprintln!(
            "LBG {n}: {:.2} s, {} points, {} iterations, converged {}",
            t.elapsed().as_secs_f64(),
            st.achieved_count,
            st.iterations,
            st.converged
        );
    }
}

#[test]
#[ignore]
fn lbg_experiment() {
    // Hysteresis schedule study: `H=0.4 DH=0.02 cargo test --test dithering lbg_experiment -- --ignored --nocapture`.
    let d = DitherOptions::default();
    let h: f64 = std::env::var("H").ok().and_then(|v| v.parse().ok()).unwrap_or(d.lbg_hysteresis);
    let dh: f64 = std::env::var("DH").ok().and_then(|v| v.parse().ok()).unwrap_or(d.lbg_hysteresis_step);
    for seed in [7, 8, 9] {
        let o = DitherOptions::default().count(CountMode::Count(4000)).seed(seed).lbg_hysteresis(h).lbg_hysteresis_step(dh);
        let st = run(&square(), &ramp(1.0, 3.0), &o);
        eprintln!("h {h} dh {dh} seed {seed}: b = {:.4} iters {} conv {}", fit_exponent(&st), st.iterations, st.converged);
    }
    eprintln!("poisson c(30) = {}", decayfab::dithering::poisson_constant(30));
}

/// LBG exponent on the ramp at large counts (the large-count stopping rule). Run with
/// `EXP_N=1000000 cargo test --release --test dithering lbg_exponent_large -- --ignored --nocapture`.
#[test]
#[ignore]
fn lbg_exponent_large() {
    let n: usize = std::env::var("EXP_N").ok().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let o = DitherOptions::default().count(CountMode::Count(n)).seed(7);
    let t = std::time::Instant::now();
    let st = run(&square(), &ramp(1.0, 3.0), &o);
    let secs = t.elapsed().as_secs_f64();
    eprintln!("LBG {n}: {secs:.2} s, iterations {}, exponent {:.4}", st.iterations, fit_exponent(&st));
}
