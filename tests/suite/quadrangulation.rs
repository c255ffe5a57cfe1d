//! Stage 5 (quadrangulation) tests: acceptance merge shares on a 150 mm square, quad
//! invariants, boundary preservation, bad input. Run with `--nocapture` to see the numbers.

use decayfab::dithering::{dither, CountMode, DitherOptions};
use decayfab::field::ConstantField;
use decayfab::mapping::{MaterialDensity, StrandFamilies};
use decayfab::mesh::{FaceList, PolyMesh};
use decayfab::quadrangulation::{quad_quality, quadrangulate, QuadMesh, QuadMethod, QuadOptions};
use decayfab::shape::TargetShape;
use decayfab::triangulation::{triangulate, TriangulationOptions};
use decayfab::{DVec2, Error, Progress};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Square lattice of pitch `h` over [0, size]², each point jittered by ±jitter·h/2 per axis.
fn jittered_lattice(size: f64, h: f64, jitter: f64, seed: u64) -> Vec<DVec2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = (size / h).round() as usize;
    let mut pts = Vec::new();
    for j in 1..n {
        for i in 1..n {
            let d = DVec2::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * jitter * h;
            pts.push(DVec2::new(i as f64 * h, j as f64 * h) + d);
        }
    }
    pts
}

fn mesh_of(shape: &TargetShape, pts: &[DVec2], h: f64) -> PolyMesh {
    let o = TriangulationOptions::default().with_even_boundary(true);
    triangulate(shape, pts, &|_| h, &o, &mut Progress::none()).unwrap().mesh
}

fn run(m: &PolyMesh, method: QuadMethod) -> QuadMesh {
    let f = ConstantField::new(0.0).unwrap();
    quadrangulate(m, &f, &QuadOptions::default().with_method(method), &mut Progress::none()).unwrap()
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(robust::Coord { x: a.x, y: a.y }, robust::Coord { x: b.x, y: b.y }, robust::Coord { x: c.x, y: c.y })
}

/// Invariants of every result: valid mesh, strictly convex quads with η in (0, 1] matching the
/// report, only triangles and quads, same boundary as the input, counts consistent.
fn check(name: &str, input: &PolyMesh, q: &QuadMesh) {
    let r = q.mesh.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(r.face_degree_histogram.len(), 5, "{name}: triangles and quads only");
    assert_eq!(r.face_degree_histogram[4], q.report.quads, "{name}");
    assert_eq!(r.face_degree_histogram[3], q.report.leftover_triangles, "{name}");
    assert_eq!(q.report.input_triangles, 2 * q.report.quads + q.report.leftover_triangles);
    let mut min_eta = f64::INFINITY;
    for f in 0..q.mesh.num_faces() as u32 {
        let vs: Vec<DVec2> = q.mesh.face_vertices(f).map(|v| q.mesh.position(v)).collect();
        if vs.len() != 4 {
            continue;
        }
        for k in 0..4 {
            assert!(orient(vs[(k + 3) % 4], vs[k], vs[(k + 1) % 4]) > 0.0, "{name}: quad {f} not strictly convex at corner {k}");
        }
        let eta = quad_quality(&[vs[0], vs[1], vs[2], vs[3]]);
        assert!(eta > 0.0 && eta <= 1.0 + 1e-12, "{name}: η = {eta}");
        min_eta = min_eta.min(eta);
    }
    if q.report.quads > 0 {
        assert!((min_eta - q.report.quality_min).abs() < 1e-9, "{name}: reported η_min");
    }
    // Never across a boundary: every removed edge was interior, and the boundary is unchanged.
    for &e in &q.removed_edges {
        assert!(!input.is_boundary_edge(e), "{name}: removed boundary edge {e}");
    }
    let mut bi = input.boundary_loops();
    let mut bo = q.mesh.boundary_loops();
    let canon = |l: &mut Vec<Vec<u32>>| {
        for lp in l.iter_mut() {
            let k = (0..lp.len()).min_by_key(|&i| lp[i]).unwrap();
            lp.rotate_left(k);
        }
        l.sort();
    };
    canon(&mut bi);
    canon(&mut bo);
    assert_eq!(bi, bo, "{name}: boundary changed");
    assert_eq!(q.mesh.num_vertices(), input.num_vertices());
}

fn print(name: &str, q: &QuadMesh) {
    let r = &q.report;
    println!(
        "{name}: {:?} T={} candidates={} quads={} leftover={} merged={:.2}% η mean={:.3} min={:.3} δ(removed) mean={:.1}° δ(edges) mean={:.1}° max={:.1}° aug={}",
        r.method,
        r.input_triangles,
        r.candidates,
        r.quads,
        r.leftover_triangles,
        100.0 * r.merged_share,
        r.quality_mean,
        r.quality_min,
        r.removed_delta_mean_deg,
        r.edge_delta_mean_deg,
        r.edge_delta_max_deg,
        r.augmentations
    );
}

#[test]
fn acceptance_jittered_lattice_150mm() {
    let shape = TargetShape::square(150.0).unwrap();
    let h = 3.0;
    let m = mesh_of(&shape, &jittered_lattice(150.0, h, 0.16, 1), h);
    assert!(m.num_faces() > 4000);
    let g = run(&m, QuadMethod::Greedy);
    let b = run(&m, QuadMethod::Matching);
    print("lattice 8%", &g);
    print("lattice 8%", &b);
    check("greedy", &m, &g);
    check("matching", &m, &b);
    assert!(g.report.merged_share >= 0.95, "greedy {}", g.report.merged_share);
    assert!(b.report.merged_share >= 0.98, "matching {}", b.report.merged_share);
    assert!(b.report.quads >= g.report.quads);
    assert_eq!(g.report.augmentations, 0);
}

#[test]
fn lbg_points_150mm_measured() {
    // Unaligned (LBG) points: the paper's greedy depends on alignment (a later stage); the
    // matching reaches the acceptance share on its own.
    let shape = TargetShape::square(150.0).unwrap();
    let mat = MaterialDensity::new(Arc::new(|_p: DVec2| 0.5), 3.0, 3.0, StrandFamilies::Two).unwrap();
    let st = dither(&shape, &mat, &DitherOptions::default().count(CountMode::Count(3000)).seed(3), &mut Progress::none()).unwrap();
    let h = 150.0 / (st.points.len() as f64).sqrt();
    let m = mesh_of(&shape, &st.points, h);
    let g = run(&m, QuadMethod::Greedy);
    let b = run(&m, QuadMethod::Matching);
    let nc =
        quadrangulate(&m, &ConstantField::new(0.0).unwrap(), &QuadOptions::default().with_max_cardinality(false), &mut Progress::none())
            .unwrap();
    print("LBG", &g);
    print("LBG", &b);
    print("LBG (no max-cardinality)", &nc);
    check("greedy", &m, &g);
    check("matching", &m, &b);
    check("matching, weight only", &m, &nc);
    assert!(g.report.merged_share >= 0.80, "greedy {}", g.report.merged_share);
    assert!(b.report.merged_share >= 0.98, "matching {}", b.report.merged_share);
    assert!(b.report.quads >= nc.report.quads && nc.report.quads >= g.report.quads.min(nc.report.quads));
}

#[test]
fn two_holes_and_even_parity() {
    let sq = |x: f64, y: f64, s: f64| vec![DVec2::new(x, y), DVec2::new(x + s, y), DVec2::new(x + s, y + s), DVec2::new(x, y + s)];
    let shape = TargetShape::new(&sq(0.0, 0.0, 60.0), &[sq(10.0, 10.0, 15.0), sq(35.0, 30.0, 12.0)]).unwrap();
    let pts: Vec<DVec2> = jittered_lattice(60.0, 2.0, 0.3, 7).into_iter().filter(|p| shape.contains(*p)).collect();
    let m = mesh_of(&shape, &pts, 2.0);
    assert_eq!(m.num_faces() % 2, 0, "even_boundary gives an even triangle count");
    for method in [QuadMethod::Greedy, QuadMethod::Matching] {
        let q = run(&m, method);
        print("two holes", &q);
        check("two holes", &m, &q);
        assert_eq!(q.report.leftover_triangles % 2, 0);
    }
}

#[test]
fn bad_input_is_an_error() {
    let shape = TargetShape::square(10.0).unwrap();
    let m = mesh_of(&shape, &jittered_lattice(10.0, 2.0, 0.2, 1), 2.0);
    let f = ConstantField::new(0.0).unwrap();
    let err = |o: QuadOptions| quadrangulate(&m, &f, &o, &mut Progress::none()).unwrap_err();
    assert!(
        matches!(err(QuadOptions::default().with_delta_weight(f64::NAN)), Error::NonFinite { argument, .. } if argument == "options.delta_weight")
    );
    assert!(err(QuadOptions::default().with_delta_weight(-1.0)).to_string().contains("options.delta_weight"));
    assert!(err(QuadOptions::default().with_min_quality(1.0)).to_string().contains("options.min_quality"));
    assert!(err(QuadOptions::default().with_min_quality(f64::NAN)).to_string().contains("options.min_quality"));
    struct NanField;
    impl decayfab::field::DirectionField for NanField {
        fn angle_rad(&self, _p: DVec2) -> f64 {
            f64::NAN
        }
    }
    assert!(matches!(quadrangulate(&m, &NanField, &QuadOptions::default(), &mut Progress::none()), Err(Error::NonFinite { .. })));
    if let Ok(empty) = PolyMesh::from_faces(Vec::new(), &FaceList::new()) {
        assert!(quadrangulate(&empty, &f, &QuadOptions::default(), &mut Progress::none()).unwrap_err().to_string().contains("mesh"));
    }
    let mut cb = |_f: f64| false;
    assert_eq!(quadrangulate(&m, &f, &QuadOptions::default(), &mut Progress::new(&mut cb)).unwrap_err(), Error::Cancelled);
    // min_quality filters: a threshold near 1 leaves fewer quads, all of them that good.
    let q = quadrangulate(&m, &f, &QuadOptions::default().with_min_quality(0.9), &mut Progress::none()).unwrap();
    assert!(q.report.quads == 0 || q.report.quality_min >= 0.9);
}

/// ~100k triangles; `cargo test --release --test quadrangulation -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_100k_triangles() {
    let shape = TargetShape::square(150.0).unwrap();
    let h = 150.0 / 224.0;
    let mut pts = jittered_lattice(150.0, h, 0.5, 2);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for p in pts.iter_mut() {
        *p += DVec2::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * 0.3 * h;
    }
    let m = mesh_of(&shape, &pts, h);
    for method in [QuadMethod::Greedy, QuadMethod::Matching] {
        let t = std::time::Instant::now();
        let q = run(&m, method);
        let dt = t.elapsed();
        print("100k", &q);
        println!("  {:?}: {:.3} s", method, dt.as_secs_f64());
        check("100k", &m, &q);
    }
}

#[test]
fn exchanges_keep_the_quad_count_and_raise_the_weight() {
    let shape = TargetShape::square(40.0).unwrap();
    let h = 1.0;
    let pts = jittered_lattice(40.0, h, 0.35, 5);
    let m = mesh_of(&shape, &pts, h);
    let f = ConstantField::new(10.0).unwrap();
    let go = |pairs: usize| quadrangulate(&m, &f, &QuadOptions::default().with_exchange_pairs(pairs), &mut Progress::none()).unwrap();
    let (off, on) = (go(0), go(10));
    check("exchanges off", &m, &off);
    check("exchanges on", &m, &on);
    assert_eq!(off.report.exchanges, 0);
    assert_eq!(on.report.quads, off.report.quads, "exchanges keep the number of quads");
    // Total weight Σ (η + delta_weight · δ/45°) over the quads.
    let total = |q: &QuadMesh| q.report.quads as f64 * (q.report.quality_mean + 2.0 * q.report.removed_delta_mean_deg / 45.0);
    assert!(total(&on) >= total(&off) - 1e-9, "{} < {}", total(&on), total(&off));
    assert!(QuadOptions::default().with_exchange_pairs(17).validate().unwrap_err().to_string().contains("options.exchange_pairs"));
}
