//! Stage 4a — direction fields: sources at closed-form points, the deviation criterion, and
//! cross-field smoothing on meshes built here (square grids, mixed tri/quad grids, a polar disk).

use decayfab::field::*;
use decayfab::{DVec2, Error, Progress};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// Difference of two line directions (mod 180°), degrees in [0, 90].
fn line_diff_deg(a_rad: f64, b_rad: f64) -> f64 {
    let d = (a_rad - b_rad).to_degrees().rem_euclid(180.0);
    d.min(180.0 - d)
}

/// Difference of two vector directions (mod 360°), degrees in [0, 180].
fn vec_diff_deg(a_rad: f64, b_rad: f64) -> f64 {
    let d = (a_rad - b_rad).to_degrees().rem_euclid(360.0);
    d.min(360.0 - d)
}

struct Mesh {
    positions: Vec<DVec2>,
    offsets: Vec<u32>,
    faces: Vec<u32>,
}

impl Mesh {
    fn view(&self) -> FaceMesh<'_> {
        FaceMesh::new(&self.positions, &self.offsets, &self.faces)
    }
    fn push_face(&mut self, vs: &[u32]) {
        self.faces.extend_from_slice(vs);
        self.offsets.push(self.faces.len() as u32);
    }
}

/// `n × n` cells of size `h` (mm) from the origin. Cells are split into two CCW triangles with
/// alternating diagonals; with `quads`, every third cell stays a quad (mixed degrees).
fn grid_mesh(n: u32, h: f64, quads: bool) -> Mesh {
    let mut m = Mesh { positions: Vec::new(), offsets: vec![0], faces: Vec::new() };
    for j in 0..=n {
        for i in 0..=n {
            m.positions.push(DVec2::new(i as f64 * h, j as f64 * h));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if quads && (i + 2 * j) % 3 == 0 {
                m.push_face(&[a, b, c, d]);
            } else if (i + j) % 2 == 0 {
                m.push_face(&[a, b, c]);
                m.push_face(&[a, c, d]);
            } else {
                m.push_face(&[a, b, d]);
                m.push_face(&[b, c, d]);
            }
        }
    }
    m
}

/// A polar disk of radius `r` about `c`: a centre vertex and `rings` rings, ring k holding 12k
/// vertices (so neighbouring radial crosses differ by < 45° even on the first ring).
fn disk_mesh(c: DVec2, r: f64, rings: u32) -> Mesh {
    let mut m = Mesh { positions: vec![c], offsets: vec![0], faces: Vec::new() };
    let mut ring_start = vec![0u32];
    for k in 1..=rings {
        ring_start.push(m.positions.len() as u32);
        let cnt = 12 * k;
        for t in 0..cnt {
            let a = TAU * t as f64 / cnt as f64;
            m.positions.push(c + r * k as f64 / rings as f64 * DVec2::new(a.cos(), a.sin()));
        }
    }
    for t in 0..12 {
        let s = ring_start[1];
        m.push_face(&[0, s + t, s + (t + 1) % 12]);
    }
    for k in 2..=rings {
        let (ni, no) = (12 * (k - 1), 12 * k);
        let (si, so) = (ring_start[k as usize - 1], ring_start[k as usize]);
        let (mut i, mut o) = (0u32, 0u32);
        while i < ni || o < no {
            let next_i = (i + 1) as f64 / ni as f64;
            let next_o = (o + 1) as f64 / no as f64;
            if o < no && (next_o <= next_i || i == ni) {
                m.push_face(&[si + i % ni, so + o, so + (o + 1) % no]);
                o += 1;
            } else {
                m.push_face(&[si + i % ni, so + o % no, si + (i + 1) % ni]);
                i += 1;
            }
        }
    }
    m
}

/// A constant angle plus per-vertex noise, looked up by the nearest grid vertex.
struct GridNoise {
    n: u32,
    h: f64,
    base_rad: f64,
    noise_rad: Vec<f64>,
}

impl DirectionField for GridNoise {
    fn angle_rad(&self, p: DVec2) -> f64 {
        let i = (p.x / self.h).round().clamp(0.0, self.n as f64) as u32;
        let j = (p.y / self.h).round().clamp(0.0, self.n as f64) as u32;
        self.base_rad + self.noise_rad[(j * (self.n + 1) + i) as usize]
    }
}

fn noisy_grid_field(n: u32, h: f64, base_deg: f64, amplitude_deg: f64, seed: u64) -> GridNoise {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise_rad = (0..(n + 1) * (n + 1)).map(|_| rng.random_range(-amplitude_deg..amplitude_deg).to_radians()).collect();
    GridNoise { n, h, base_rad: base_deg.to_radians(), noise_rad }
}

fn mean(v: impl IntoIterator<Item = f64>) -> f64 {
    let (s, c) = v.into_iter().fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
    s / c as f64
}

// ---------------------------------------------------------------- sources

#[test]
fn constant_field_everywhere() {
    let f = ConstantField::new(37.5).unwrap();
    for p in [DVec2::ZERO, DVec2::new(-1e6, 3.0), DVec2::new(150.0, 150.0)] {
        assert_eq!(f.angle_rad(p), 37.5f64.to_radians());
        assert_eq!(f.confidence(p), 1.0);
    }
    assert_eq!(f.angle_deg(), 37.5);
    assert!(matches!(ConstantField::new(f64::NAN), Err(Error::NonFinite { .. })));
}

#[test]
fn radial_and_tangential_about_a_point() {
    let c = DVec2::new(1.0, 2.0);
    let r = RadialField::new(c).unwrap();
    let t = TangentialField::new(c).unwrap();
    for (p, deg) in [((4.0, 2.0), 0.0), ((1.0, 5.0), 90.0), ((-2.0, -1.0), -135.0), ((2.0, 2.0 + 3f64.sqrt()), 60.0)] {
        let p = DVec2::new(p.0, p.1);
        assert!(vec_diff_deg(r.angle_rad(p), f64::to_radians(deg)) < 1e-12, "radial at {p}");
        assert!(vec_diff_deg(t.angle_rad(p), f64::to_radians(deg + 90.0)) < 1e-12, "tangential at {p}");
        assert_eq!(r.confidence(p), 1.0);
        // As crosses they coincide.
        assert!(angle_deviation_rad(r.angle_rad(p), t.angle_rad(p)) < 1e-12);
    }
    assert_eq!(r.confidence(c), 0.0);
    assert_eq!(t.confidence(c), 0.0);
}

#[test]
fn polyline_tangent_on_and_off_segments() {
    let pts = [DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(0.0, 20.0)];
    let f = PolylineTangent::new(&pts, false, 0.0).unwrap();
    let cases = [
        ((5.0, 0.0), 0.0),    // on segment 0
        ((5.0, -3.0), 0.0),   // below segment 0
        ((10.0, 4.0), 90.0),  // on segment 1
        ((12.0, 5.0), 90.0),  // right of segment 1
        ((5.0, 15.0), 135.0), // on segment 2
        ((4.0, 19.0), 135.0), // off segment 2
        ((-3.0, -4.0), 0.0),  // beyond the start: nearest is segment 0's end point
    ];
    for ((x, y), deg) in cases {
        let a = f.angle_rad(DVec2::new(x, y));
        assert!(vec_diff_deg(a, f64::to_radians(deg)) < 1e-12, "at ({x}, {y}): {} vs {deg}", a.to_degrees());
        assert_eq!(f.confidence(DVec2::new(x, y)), 1.0);
    }
    // Closed: the point just left of the closing segment (0,20)→(0,0) sees it (vertical).
    let closed = PolylineTangent::new(&pts, true, 0.0).unwrap();
    assert!(line_diff_deg(closed.angle_rad(DVec2::new(-1.0, 10.0)), PI / 2.0) < 1e-12);
    // Blended: far from the corner the nearest segment still dominates.
    let blended = PolylineTangent::new(&pts, false, 1.0).unwrap();
    assert!(angle_deviation_deg(blended.angle_rad(DVec2::new(3.0, -1.0)).to_degrees(), 0.0) < 1e-6);
}

#[test]
fn gradient_and_isoline_of_a_linear_ramp() {
    let ramp = Arc::new(|p: DVec2| 0.2 + 0.003 * p.x + 0.004 * p.y);
    let g = DensityGradient::new(ramp);
    let iso = DensityIsoline::new(g.clone());
    let slope = 4f64.atan2(3.0);
    for p in [DVec2::new(10.0, 20.0), DVec2::new(75.0, 75.0), DVec2::new(140.0, 5.0)] {
        assert!(vec_diff_deg(g.angle_rad(p), slope) < 1e-9, "gradient at {p}");
        assert!((g.gradient(p) - DVec2::new(0.003, 0.004)).length() < 1e-12);
        assert_eq!(g.confidence(p), 1.0);
        let (gi, ii) = (g.angle_rad(p), iso.angle_rad(p));
        assert!((gi - ii).cos().abs() < 1e-12, "isoline ⟂ gradient at {p}");
        assert!(vec_diff_deg(ii, slope + PI / 2.0) < 1e-9);
    }
}

#[test]
fn gyroid_gradient_matches_the_analytic_derivative() {
    let period = 20.0;
    let k = TAU / period;
    let z0: f64 = 3.0;
    let rho = move |p: DVec2| {
        0.5 + 0.25 * ((k * p.x).sin() * (k * p.y).cos() + (k * p.y).sin() * (k * z0).cos() + (k * z0).sin() * (k * p.x).cos())
    };
    let grad = move |p: DVec2| {
        0.25 * k
            * DVec2::new(
                (k * p.x).cos() * (k * p.y).cos() - (k * z0).sin() * (k * p.x).sin(),
                -(k * p.x).sin() * (k * p.y).sin() + (k * p.y).cos() * (k * z0).cos(),
            )
    };
    let g = DensityGradient::new(Arc::new(rho)).with_step_mm(0.05).unwrap();
    let mut worst: f64 = 0.0;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut checked = 0;
    for _ in 0..200 {
        let p = DVec2::new(rng.random_range(0.0..150.0), rng.random_range(0.0..150.0));
        let exact = grad(p);
        if exact.length() < 0.01 {
            continue; // near a critical point the angle is ill-conditioned
        }
        checked += 1;
        worst = worst.max(vec_diff_deg(g.angle_rad(p), exact.y.atan2(exact.x)));
        assert!((g.gradient(p) - exact).length() < 1e-5 * exact.length().max(1.0));
    }
    assert!(checked > 100, "{checked}");
    assert!(worst < 0.01, "worst angle error {worst}°");
}

#[test]
fn structure_tensor_finds_stripe_direction() {
    // 0.5 mm pixels over 64 × 64 mm; sinusoidal stripes of period 8 mm whose wave vector points
    // along `wave_deg`; the isolines (stripes) run at wave_deg + 90°.
    let (w, h, size) = (128usize, 128usize, 64.0);
    let min = DVec2::new(-10.0, 5.0);
    for wave_deg in [0.0f64, 30.0, 73.0, 135.0] {
        let kv = TAU / 8.0 * DVec2::new(wave_deg.to_radians().cos(), wave_deg.to_radians().sin());
        let mut px = vec![0u8; w * h];
        for r in 0..h {
            for c in 0..w {
                let p = min + DVec2::new((c as f64 + 0.5) * size / w as f64, size - (r as f64 + 0.5) * size / h as f64);
                px[r * w + c] = (127.5 + 127.0 * kv.dot(p).sin()).round() as u8;
            }
        }
        let f = StructureTensorField::from_grey_u8(w, h, &px, min, DVec2::splat(size), 4.0).unwrap();
        let mut worst: f64 = 0.0;
        for q in [DVec2::new(20.0, 35.0), DVec2::new(5.0, 20.0), DVec2::new(40.0, 55.0)] {
            worst = worst.max(line_diff_deg(f.angle_rad(q), (wave_deg + 90.0).to_radians()));
            assert!(f.confidence(q) > 0.9, "coherence {} at {q}", f.confidence(q));
        }
        assert!(worst < 1.0, "stripes at wave {wave_deg}°: worst error {worst}°");
    }
}

#[test]
fn user_samples_interpolate_crosses() {
    let pts = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(0.0, 10.0)];
    let s = UserSamples::new(&pts, &[0.0, 20.0, 100.0]).unwrap();
    assert_eq!(s.angle_rad(pts[0]), 0.0);
    assert_eq!(s.angle_rad(pts[1]), 20f64.to_radians());
    assert_eq!(s.angle_rad(pts[2]), 100f64.to_radians(), "the input angle itself, not reduced mod 90°");
    // 100° ≡ 10° as a cross; at the circumcentre (5, 5) all three weigh the same: the mean of
    // crosses 0°, 20°, 10° is 10° (symmetric) with confidence (1 + 2cos 40°)/3.
    let c = DVec2::new(5.0, 5.0);
    assert!(angle_deviation_deg(s.angle_rad(c).to_degrees(), 10.0) < 1e-9, "{}", s.angle_rad(c).to_degrees());
    let expected = (1.0 + 2.0 * 40f64.to_radians().cos()) / 3.0;
    assert!((s.confidence(c) - expected).abs() < 1e-12);
    // Opposite crosses (0°, 45°) cancel half-way.
    let opp = UserSamples::new(&[DVec2::ZERO, DVec2::X], &[0.0, 45.0]).unwrap();
    assert!(opp.confidence(DVec2::new(0.5, 0.0)) < 1e-12);
}

#[test]
fn principal_stress_of_known_tensors() {
    let cases = [
        (StressTensor { xx: 3.0, yy: 1.0, xy: 1.0 }, 22.5, 2f64.sqrt() / 2.0),
        (StressTensor { xx: 0.0, yy: 0.0, xy: 1.0 }, 45.0, 1.0), // pure shear: σ1 = 1, σ2 = −1
        (StressTensor { xx: 1.0, yy: 0.0, xy: 0.0 }, 0.0, 1.0),  // uniaxial
        (StressTensor { xx: -1.0, yy: 4.0, xy: 0.0 }, 90.0, 1.0),
        (StressTensor { xx: 2.0, yy: 2.0, xy: 0.0 }, 0.0, 0.0), // hydrostatic: no direction
    ];
    for (s, deg, conf) in cases {
        let (a, c) = principal_stress_direction(s);
        assert!(line_diff_deg(a, f64::to_radians(deg)) < 1e-12, "{s:?}: {}", a.to_degrees());
        assert!((c - conf).abs() < 1e-12, "{s:?}: {c}");
    }
    let f = PrincipalStress::new(Arc::new(|p: DVec2| StressTensor { xx: p.x, yy: 0.0, xy: 0.0 }));
    assert_eq!(f.confidence(DVec2::new(2.0, 0.0)), 1.0);
    assert_eq!(f.confidence(DVec2::ZERO), 0.0);
    let g = PrincipalStress::new(Arc::new(|_p: DVec2| StressTensor { xx: f64::NAN, yy: 0.0, xy: 0.0 }));
    assert_eq!(g.confidence(DVec2::ZERO), 0.0);
}

#[test]
fn rotated_by_45_degrees() {
    let f = Rotated::new(RadialField::new(DVec2::ZERO).unwrap(), 45.0).unwrap();
    assert!(vec_diff_deg(f.angle_rad(DVec2::new(0.0, 2.0)), 135f64.to_radians()) < 1e-12);
    assert_eq!(f.confidence(DVec2::ZERO), 0.0);
}

// ---------------------------------------------------------------- deviation

#[test]
fn angle_deviation_criterion() {
    assert_eq!(angle_deviation_deg(30.0, 30.0), 0.0);
    assert!(angle_deviation_deg(120.0, 30.0) < 1e-12, "90° rotated is aligned");
    assert!(angle_deviation_deg(210.0, 30.0) < 1e-12, "reversed edge is aligned");
    assert!((angle_deviation_deg(75.0, 30.0) - 45.0).abs() < 1e-12, "diagonal");
    assert!((angle_deviation_rad(PI / 4.0, 0.0) - PI / 4.0).abs() < 1e-15);
    assert!((angle_deviation_deg(40.0, 0.0) - 40.0).abs() < 1e-12);
    assert!((angle_deviation_deg(50.0, 0.0) - 40.0).abs() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..1000 {
        let (a, b) = (rng.random_range(-400.0..400.0), rng.random_range(-400.0..400.0));
        let d = angle_deviation_deg(a, b);
        assert!((0.0..=45.0).contains(&d));
        assert!((d - angle_deviation_deg(b, a)).abs() < 1e-9, "symmetric");
        assert!((d - angle_deviation_rad(f64::to_radians(a), f64::to_radians(b)).to_degrees()).abs() < 1e-9);
    }
}

#[test]
fn deviation_histogram_counts() {
    let h = deviation_histogram_deg(&[0.0, 5.0, 5.0, 44.9, 45.0, 22.5, 9.99], 9).unwrap();
    assert_eq!(h, vec![1, 3, 0, 0, 1, 0, 0, 0, 2]);
    assert_eq!(h.iter().sum::<u64>(), 7);
    assert!(deviation_histogram_deg(&[46.0], 9).is_err());
    assert!(deviation_histogram_deg(&[f64::NAN], 9).is_err());
    assert!(deviation_histogram_deg(&[1.0], 0).is_err());
}

#[test]
fn edge_deviations_on_a_grid() {
    let m = grid_mesh(4, 1.0, false);
    let topo = MeshTopology::build(m.view()).unwrap();
    let dev = edge_deviations_deg(&m.positions, &topo.edges, &ConstantField::new(90.0).unwrap()).unwrap();
    let axis = dev.iter().filter(|d| **d < 1e-9).count();
    let diag = dev.iter().filter(|d| (**d - 45.0).abs() < 1e-9).count();
    assert_eq!((axis, diag), (2 * 4 * 5, 16), "40 axis edges at 0°, 16 diagonals at 45°");
    assert!(edge_deviations_deg(&m.positions, &[[0, 99]], &ConstantField::new(0.0).unwrap()).is_err());
}

// ---------------------------------------------------------------- smoothing

fn smooth(m: &Mesh, f: &dyn DirectionField, o: &CrossFieldOptions) -> CrossField {
    smooth_cross_field(m.view(), f, o, &mut Progress::none()).unwrap()
}

#[test]
fn constant_field_stays_constant() {
    for quads in [false, true] {
        let m = grid_mesh(20, 2.5, quads);
        let f = ConstantField::new(30.0).unwrap();
        for b in [BoundaryAlignment::Off, BoundaryAlignment::Soft { weight: 10.0 }] {
            let o = CrossFieldOptions::default().boundary_alignment(b).boundary_offset_deg(30.0);
            let r = smooth(&m, &f, &o);
            let worst = r.angles_rad.iter().map(|a| angle_deviation_deg(a.to_degrees(), 30.0)).fold(0.0, f64::max);
            assert!(worst < 1e-6, "quads {quads}, {b:?}: worst {worst}°");
            assert!(r.residual <= 1e-8 && r.converged, "residual {}", r.residual);
            assert!(r.singularities.is_empty());
            assert!(r.magnitudes.iter().all(|m| (m - 1.0).abs() < 1e-6));
        }
    }
}

#[test]
fn noisy_constant_field_smooths_towards_the_constant() {
    let (n, h) = (30, 1.0);
    for quads in [false, true] {
        let m = grid_mesh(n, h, quads);
        let f = noisy_grid_field(n, h, 20.0, 20.0, 7);
        let before = mean(m.positions.iter().map(|&p| angle_deviation_deg(f.angle_rad(p).to_degrees(), 20.0)));
        let r = smooth(&m, &f, &CrossFieldOptions::default());
        let after = mean(r.angles_rad.iter().map(|a| angle_deviation_deg(a.to_degrees(), 20.0)));
        println!("quads {quads}: mean deviation {before:.3}° → {after:.3}° (×{:.1}), {} CG iterations", before / after, r.iterations);
        assert!(r.converged && r.residual <= 1e-8);
        assert!(before > 9.0, "noise level {before}");
        assert!(before / after > 4.0, "smoothing reduced deviation only ×{:.2}", before / after);
        assert!(r.singularities.is_empty(), "{:?}", r.singularities);
        // Stronger smoothing smooths more.
        let r2 = smooth(&m, &f, &CrossFieldOptions::default().data_weight(0.01));
        let after2 = mean(r2.angles_rad.iter().map(|a| angle_deviation_deg(a.to_degrees(), 20.0)));
        assert!(after2 < after, "{after2} vs {after}");
    }
}

#[test]
fn boundary_alignment_on_a_square() {
    let (n, h) = (20, 1.0);
    let m = grid_mesh(n, h, false);
    let f = ConstantField::new(30.0).unwrap();
    let topo = MeshTopology::build(m.view()).unwrap();
    let dist = |p: DVec2| p.x.min(p.y).min(n as f64 * h - p.x).min(n as f64 * h - p.y);
    let profile = |r: &CrossField, d: f64| {
        mean(
            m.positions
                .iter()
                .zip(&r.angles_rad)
                .filter(|(p, _)| (dist(**p) - d).abs() < 1e-9)
                .map(|(_, a)| angle_deviation_deg(a.to_degrees(), 0.0)),
        )
    };
    for b in [BoundaryAlignment::Hard, BoundaryAlignment::Soft { weight: 100.0 }] {
        let r = smooth(&m, &f, &CrossFieldOptions::default().boundary_alignment(b));
        let p: Vec<f64> = (0..=10).map(|d| profile(&r, d as f64)).collect();
        println!("{b:?}: deviation from the boundary direction by distance: {:?}", p.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>());
        for (v, a) in r.angles_rad.iter().enumerate() {
            if topo.vertex_is_boundary[v] {
                let limit = if b == BoundaryAlignment::Hard { 1e-9 } else { 1.0 };
                assert!(angle_deviation_deg(a.to_degrees(), 0.0) < limit, "boundary vertex {v}: {}", a.to_degrees());
            }
        }
        assert!(p[1] < 15.0, "one edge in: {}", p[1]);
        assert!(p.windows(2).all(|w| w[1] >= w[0] - 1e-9), "alignment fades with distance: {p:?}");
        assert!(p[10] > 20.0, "far inside the data (30°) dominates: {}", p[10]);
        // Poincaré–Hopf: a square's four 90° corners absorb the boundary's turning; index sum 0.
        assert_eq!(r.singularities.iter().map(|s| s.index_quarters).sum::<i32>(), 0);
    }
    // Offsetting the boundary by 30° makes it agree with the data: nothing to fight.
    let r = smooth(&m, &f, &CrossFieldOptions::default().boundary_alignment(BoundaryAlignment::Hard).boundary_offset_deg(30.0));
    assert!(r.angles_rad.iter().all(|a| angle_deviation_deg(a.to_degrees(), 30.0) < 1e-6));
}

#[test]
fn radial_field_on_a_disk_has_total_index_plus_one() {
    let c = DVec2::new(50.0, 50.0);
    let (radius, rings) = (40.0, 10);
    let m = disk_mesh(c, radius, rings);
    MeshTopology::build(m.view()).unwrap();
    // A radial cross field about the centre has index +1 there (z = e^{4iθ} winds 4 times);
    // on a disk with boundary alignment Poincaré–Hopf gives Σ index = χ(disk) = +1 = 4 quarters.
    let radial = RadialField::new(c).unwrap();
    for b in [BoundaryAlignment::Off, BoundaryAlignment::Hard, BoundaryAlignment::Soft { weight: 10.0 }] {
        let r = smooth(&m, &radial, &CrossFieldOptions::default().boundary_alignment(b));
        let total: i32 = r.singularities.iter().map(|s| s.index_quarters).sum();
        let far = r.singularities.iter().map(|s| s.position.distance(c)).fold(0.0, f64::max);
        println!("{b:?}: {} singular faces, Σ index = {}/4, farthest {far:.2} mm from the centre", r.singularities.len(), total);
        assert_eq!(total, 4, "{:?}", r.singularities);
        assert!(r.singularities.iter().all(|s| s.index_quarters > 0), "no spurious ± pairs: {:?}", r.singularities);
        assert!(far < 1.5 * radius / rings as f64, "singularities must sit at the centre: {far} mm");
        assert!(r.magnitudes[0] < 0.1, "|z| vanishes at the singular centre: {}", r.magnitudes[0]);
    }
    // Tangential is the same cross field.
    let a = smooth(&m, &radial, &CrossFieldOptions::default());
    let t = smooth(&m, &TangentialField::new(c).unwrap(), &CrossFieldOptions::default());
    let worst = a.angles_rad.iter().zip(&t.angles_rad).skip(1).map(|(x, y)| angle_deviation_rad(*x, *y)).fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
    // A constant field on the disk without boundary alignment has no singularity...
    let k = smooth(&m, &ConstantField::new(10.0).unwrap(), &CrossFieldOptions::default());
    assert!(k.singularities.is_empty());
    // ...but aligned to the round boundary it must carry index +1 in total.
    let kb = smooth(&m, &ConstantField::new(10.0).unwrap(), &CrossFieldOptions::default().boundary_alignment(BoundaryAlignment::Hard));
    println!(
        "constant + hard boundary on the disk: {:?}",
        kb.singularities.iter().map(|s| (s.index_quarters, s.position)).collect::<Vec<_>>()
    );
    assert_eq!(kb.singularities.iter().map(|s| s.index_quarters).sum::<i32>(), 4);
    assert_eq!(kb.singularities.len(), 4, "the data pulls the +1 apart into four +1/4 singularities");
}

#[test]
fn cancel_from_progress_callback() {
    let (n, h) = (30, 1.0);
    let m = grid_mesh(n, h, false);
    let f = noisy_grid_field(n, h, 0.0, 30.0, 1);
    let mut calls = 0;
    let mut last = 0.0;
    let mut cb = |x: f64| {
        calls += 1;
        last = x;
        calls < 3
    };
    let r = smooth_cross_field(m.view(), &f, &CrossFieldOptions::default(), &mut Progress::new(&mut cb));
    assert_eq!(r, Err(Error::Cancelled));
    assert_eq!(calls, 3);
    assert!((0.0..=1.0).contains(&last));
    // The same run without cancelling reports fractions up to the end.
    let mut fr = Vec::new();
    let mut cb2 = |x: f64| {
        fr.push(x);
        true
    };
    let r = smooth_cross_field(m.view(), &f, &CrossFieldOptions::default(), &mut Progress::new(&mut cb2)).unwrap();
    assert_eq!(fr.len() as u32, r.iterations);
    assert!(*fr.last().unwrap() > 0.99, "{:?}", fr.last());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let m = grid_mesh(3, 1.0, true);
    let f = ConstantField::new(0.0).unwrap();
    let o = CrossFieldOptions::default();
    let run = |p: &[DVec2], off: &[u32], fv: &[u32], o: &CrossFieldOptions| {
        smooth_cross_field(FaceMesh::new(p, off, fv), &f, o, &mut Progress::none())
    };
    // Face index out of range.
    let mut fv = m.faces.clone();
    fv[4] = 1000;
    let e = run(&m.positions, &m.offsets, &fv, &o).unwrap_err();
    assert!(e.to_string().contains("face_vertices[4]") && e.to_string().contains("1000"), "{e}");
    // NaN position.
    let mut p = m.positions.clone();
    p[5].x = f64::NAN;
    assert!(matches!(run(&p, &m.offsets, &m.faces, &o), Err(Error::NonFinite { .. })));
    // Mismatched lengths: offsets promise more vertices than given, or fewer.
    assert!(run(&m.positions, &m.offsets, &m.faces[..m.faces.len() - 1], &o).is_err());
    assert!(run(&m.positions, &m.offsets[..m.offsets.len() - 1], &m.faces, &o).is_err());
    // A face of two vertices; a clockwise face.
    assert!(run(&m.positions, &[0, 2], &[0, 1], &o).is_err());
    assert!(run(&m.positions, &[0, 3], &[0, 4, 1], &o).is_err());
    // Bad options.
    for bad in [
        o.smoothness(-1.0),
        o.data_weight(f64::NAN),
        o.tolerance(0.0),
        o.tolerance(2.0),
        o.max_iterations(0),
        o.boundary_alignment(BoundaryAlignment::Soft { weight: 0.0 }),
        o.boundary_offset_deg(f64::INFINITY),
    ] {
        assert!(run(&m.positions, &m.offsets, &m.faces, &bad).is_err(), "{bad:?}");
    }
    // Nothing to align to.
    let e = run(&m.positions, &m.offsets, &m.faces, &o.data_weight(0.0)).unwrap_err();
    assert!(e.to_string().contains("field"), "{e}");
    // A field returning NaN angles.
    struct Nan;
    impl DirectionField for Nan {
        fn angle_rad(&self, _p: DVec2) -> f64 {
            f64::NAN
        }
    }
    assert!(matches!(smooth_cross_field(m.view(), &Nan, &o, &mut Progress::none()), Err(Error::NonFinite { .. })));
    // Empty mesh: no faces, no vertices → nothing to align to, an error.
    assert!(run(&[], &[0], &[], &o).is_err());
}

#[test]
fn max_iterations_limit_is_reported_not_an_error() {
    let (n, h) = (30, 1.0);
    let m = grid_mesh(n, h, false);
    let f = noisy_grid_field(n, h, 0.0, 30.0, 2);
    let r = smooth(&m, &f, &CrossFieldOptions::default().max_iterations(2));
    assert_eq!(r.iterations, 2);
    assert!(!r.converged && r.residual > 1e-8);
}

#[test]
fn smoothing_is_independent_of_the_length_unit() {
    // Uniform edge weights and per-vertex data weights: scaling the mesh changes nothing, from
    // micrometre cells to 10 m cells.
    let n = 12;
    let reference = {
        let m = grid_mesh(n, 1.0, true);
        smooth(&m, &noisy_grid_field(n, 1.0, 10.0, 25.0, 5), &CrossFieldOptions::default().boundary_alignment(BoundaryAlignment::Hard))
    };
    for h in [1e-3, 1e4] {
        let m = grid_mesh(n, h, true);
        let r =
            smooth(&m, &noisy_grid_field(n, h, 10.0, 25.0, 5), &CrossFieldOptions::default().boundary_alignment(BoundaryAlignment::Hard));
        let worst = r.angles_rad.iter().zip(&reference.angles_rad).map(|(a, b)| angle_deviation_rad(*a, *b)).fold(0.0, f64::max);
        assert!(worst < 1e-9, "h = {h}: {worst}");
        assert_eq!(r.singularities.len(), reference.singularities.len());
    }
}

#[test]
fn isolated_and_duplicate_vertices_are_tolerated() {
    // Two extra vertices used by no face, one on top of an existing vertex.
    let mut m = grid_mesh(4, 1.0, false);
    m.positions.push(DVec2::new(1.0, 1.0));
    m.positions.push(DVec2::new(-5.0, 2.0));
    let r = smooth(&m, &ConstantField::new(12.0).unwrap(), &CrossFieldOptions::default().boundary_alignment(BoundaryAlignment::Hard));
    assert_eq!(r.angles_rad.len(), m.positions.len());
    let last = *r.angles_rad.last().unwrap();
    assert!(angle_deviation_deg(last.to_degrees(), 12.0) < 1e-9, "an isolated vertex keeps its data: {}", last.to_degrees());
    assert!(r.converged);
}
