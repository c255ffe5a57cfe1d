//! Triangulation over a corpus of nasty inputs; every case is checked for the same invariants.

use decayfab::mesh::PolyMesh;
use decayfab::shape::{circle_ring, TargetShape};
use decayfab::triangulation::{triangulate, Triangulation, TriangulationOptions};
use decayfab::{DVec2, Error, Progress};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
    vec![v(x, y), v(x + s, y), v(x + s, y + s), v(x, y + s)]
}

fn random_in(shape: &TargetShape, n: usize, seed: u64) -> Vec<DVec2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let b = shape.bbox();
    let mut out = Vec::new();
    while out.len() < n {
        let p = b.min + (b.max - b.min) * v(rng.random::<f64>(), rng.random::<f64>());
        if shape.contains(p) {
            out.push(p);
        }
    }
    out
}

fn third(m: &PolyMesh, h: u32) -> u32 {
    m.origin(m.prev(h))
}

fn c(p: DVec2) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

/// All invariants of a triangulated domain; returns the triangulation for extra checks.
fn check(name: &str, shape: &TargetShape, points: &[DVec2], spacing: f64, opts: TriangulationOptions) -> Triangulation {
    let t = triangulate(shape, points, &|_| spacing, &opts, &mut Progress::none()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let m = &t.mesh;
    let r = m.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    let h = shape.holes().len();
    assert_eq!(r.components, 1, "{name}: one component");
    assert_eq!(r.holes, h, "{name}: holes");
    assert_eq!(r.boundary_vertices, t.boundary_vertex_count, "{name}: V_b");
    assert_eq!((0..m.num_vertices() as u32).filter(|&v| m.is_boundary_vertex(v)).count(), t.boundary_vertex_count, "{name}: V_b");
    let (nv, nb, nt) = (m.num_vertices() as i64, t.boundary_vertex_count as i64, m.num_faces() as i64);
    assert_eq!(nt, 2 * nv - nb - 2 + 2 * h as i64, "{name}: T = 2V - V_b - 2 + 2H");
    assert_eq!(r.face_degree_histogram, vec![0, 0, 0, m.num_faces()], "{name}: triangles only");
    for f in 0..m.num_faces() as u32 {
        let cen = m.face_centroid(f);
        assert!(shape.contains(cen), "{name}: face {f} centroid {cen:?} outside the shape or in a hole");
    }
    // Empty circumcircle on every interior edge (all constraints are boundary edges).
    for e in 0..m.num_edges() as u32 {
        if m.is_boundary_edge(e) {
            continue;
        }
        let h0 = 2 * e;
        let (a, b) = (m.position(m.origin(h0)), m.position(m.dest(h0)));
        let cc = m.position(third(m, h0));
        let d = m.position(third(m, h0 + 1));
        let ic = robust::incircle(c(a), c(b), c(cc), c(d));
        assert!(ic <= 0.0, "{name}: edge {e} is not locally Delaunay (incircle {ic})");
    }
    // Sample bookkeeping.
    assert_eq!(t.sample_vertex.len(), points.len());
    for (i, (p, sv)) in points.iter().zip(&t.sample_vertex).enumerate() {
        if let Some(vx) = sv {
            assert_eq!(m.position(*vx), *p + DVec2::ZERO, "{name}: point {i} maps to a vertex elsewhere");
        } else if opts.clearance == 0.0 {
            assert!(!shape.contains(*p), "{name}: point {i} {p:?} is inside but not a vertex");
        }
    }
    let kept = t.sample_vertex.iter().filter(|s| s.is_some()).count();
    assert_eq!(kept + t.dropped_close + t.dropped_outside, points.len(), "{name}: every point accounted for");
    t
}

fn zero() -> TriangulationOptions {
    TriangulationOptions::default().with_clearance(0.0)
}

#[test]
fn random_square() {
    let s = TargetShape::square(10.0).unwrap();
    let pts = random_in(&s, 2000, 1);
    let t = check("random", &s, &pts, 0.3, zero());
    assert_eq!(t.dropped_outside + t.dropped_close + t.merged_duplicates, 0);
    // Resampled boundary: ~ 40 mm / 0.3 mm pieces.
    assert!((130..=140).contains(&t.boundary_vertex_count), "V_b = {}", t.boundary_vertex_count);
    // Default clearance drops some near-boundary points, counted.
    let d = check("random clearance", &s, &pts, 0.3, TriangulationOptions::default());
    assert!(d.dropped_close > 0);
    for (p, sv) in pts.iter().zip(&d.sample_vertex) {
        if sv.is_none() {
            assert!(-s.signed_distance(*p) < 0.5 * 0.3 + 1e-12, "{p:?} dropped but far from the boundary");
        }
    }
}

#[test]
fn collinear_points() {
    let s = TargetShape::square(10.0).unwrap();
    let mut pts: Vec<DVec2> = (1..100).map(|i| v(i as f64 * 0.1, i as f64 * 0.1)).collect();
    pts.extend((1..50).map(|i| v(i as f64 * 0.2, 5.0)));
    check("collinear", &s, &pts, 1.0, zero());
    // only collinear points and no resampling
    check("collinear raw", &s, &pts[..99], 1.0, zero().with_resample_boundary(false));
}

#[test]
fn exact_and_near_duplicates() {
    let s = TargetShape::square(10.0).unwrap();
    let base = random_in(&s, 200, 2);
    let mut pts = Vec::new();
    for p in &base {
        pts.extend([*p, *p, *p]);
    }
    let t = check("dups", &s, &pts, 0.5, zero());
    assert_eq!(t.merged_duplicates, 400);
    assert_eq!(t.mesh.num_vertices(), t.boundary_vertex_count + 200);
    assert_eq!(t.sample_vertex[0], t.sample_vertex[2]);
    // negative zero is the same point as zero
    let z = check("neg zero", &s, &[v(5.0, 5.0), v(-0.0 + 5.0, 5.0)], 1.0, zero());
    assert_eq!(z.merged_duplicates, 1);
    let near: Vec<DVec2> = base.iter().flat_map(|p| [*p, *p + v(1e-9, 0.0), *p + v(0.0, 1e-9)]).collect();
    let t = check("near dups", &s, &near, 0.5, zero());
    assert_eq!(t.merged_duplicates, 0);
    assert_eq!(t.mesh.num_vertices(), t.boundary_vertex_count + 600);
}

#[test]
fn slivers() {
    let s = TargetShape::new(&[v(0., 0.), v(100., 0.), v(100., 1e-3), v(0., 1e-3)], &[]).unwrap();
    let pts: Vec<DVec2> = (1..200).map(|i| v(i as f64 * 0.5, 5e-4 + 1e-10 * (i as f64).sin())).collect();
    check("sliver domain", &s, &pts, 0.7, zero());
    let s = TargetShape::square(10.0).unwrap();
    let pts: Vec<DVec2> = (1..300).map(|i| v(0.03 * i as f64, 5.0 + 1e-12 * (i % 3) as f64)).collect();
    check("near-collinear", &s, &pts, 1.0, zero());
}

#[test]
fn integer_grid_is_cocircular_but_delaunay() {
    let s = TargetShape::square(20.0).unwrap();
    let pts: Vec<DVec2> = (1..20).flat_map(|i| (1..20).map(move |j| v(i as f64, j as f64))).collect();
    let t = check("grid", &s, &pts, 1.0, zero());
    assert_eq!(t.boundary_vertex_count, 80);
    assert_eq!(t.mesh.num_vertices(), 21 * 21);
    assert_eq!(t.mesh.num_faces(), 2 * 400);
    // Deterministic.
    let t2 = check("grid again", &s, &pts, 1.0, zero());
    assert_eq!(t.mesh, t2.mesh);
}

#[test]
fn tiny_and_huge_coordinates() {
    let s = TargetShape::square(1e-6).unwrap();
    let pts = random_in(&s, 500, 3);
    check("tiny", &s, &pts, 1e-7, zero());
    let s = TargetShape::new(&sq(-1e6, -1e6, 2e6), &[sq(-1e5, -1e5, 2e5)]).unwrap();
    let pts = random_in(&s, 500, 4);
    check("huge", &s, &pts, 1e5, zero());
    let s = TargetShape::new(&sq(1e6, 1e6, 1.0), &[]).unwrap();
    let pts = random_in(&s, 300, 5);
    check("far offset", &s, &pts, 0.1, zero());
}

#[test]
fn several_holes() {
    let mut tri = vec![v(60., 60.), v(80., 60.), v(70., 80.)];
    tri.reverse();
    let s = TargetShape::new(&sq(0., 0., 100.), &[sq(10., 10., 20.), circle_ring(v(70., 25.), 12., 40), tri]).unwrap();
    // points everywhere in the box, including in holes and outside: holes must drop them
    let b = TargetShape::square(100.0).unwrap();
    let pts = random_in(&b, 3000, 6);
    let t = check("holes", &s, &pts, 2.0, zero());
    assert!(t.dropped_outside > 0);
    let outside: Vec<DVec2> = vec![v(-5., 5.), v(200., 0.), v(15., 15.)];
    let t = check("outside", &s, &outside, 2.0, zero());
    assert_eq!(t.dropped_outside, 3);
}

#[test]
fn points_exactly_on_the_boundary() {
    let s = TargetShape::new(&sq(0., 0., 10.), &[sq(4., 4., 2.)]).unwrap();
    let mut pts = vec![v(0., 0.), v(10., 10.), v(0., 3.3), v(7.77, 0.), v(10., 1.234), v(4., 5.5), v(5.25, 6.), v(5., 5.), v(0., 3.3)];
    pts.extend(random_in(&s, 100, 7));
    let t = check("on boundary", &s, &pts, 0.9, zero());
    assert_eq!(t.samples_on_boundary, 6, "edge points spliced into rings");
    for i in [2, 3, 4, 5, 6] {
        assert!(t.mesh.is_boundary_vertex(t.sample_vertex[i].unwrap()));
    }
    assert_eq!(t.sample_vertex[2], t.sample_vertex[8]);
    // With the default clearance they are dropped as close.
    let d = check("on boundary, clearance", &s, &pts, 0.9, TriangulationOptions::default());
    assert!(d.dropped_close >= 7);
    // Without resampling, on-boundary points still become boundary vertices.
    check("on boundary raw", &s, &pts, 0.9, zero().with_resample_boundary(false));
}

#[test]
fn even_parity() {
    let shapes = [
        TargetShape::square(10.0).unwrap(),
        TargetShape::new(&sq(0., 0., 10.), &[sq(3., 3., 2.)]).unwrap(),
        TargetShape::circle(v(0., 0.), 5.0, 37).unwrap(),
        TargetShape::new(&[v(0., 0.), v(7., 0.), v(0., 3.)], &[]).unwrap(),
    ];
    let mut splits = 0;
    for (k, s) in shapes.iter().enumerate() {
        for sp in [0.37, 0.5, 0.71, 1.3] {
            let pts = random_in(s, 150, 10 + k as u64);
            let t = check("parity", s, &pts, sp, TriangulationOptions::default().with_even_boundary(true));
            assert_eq!(t.boundary_vertex_count % 2, 0, "shape {k} spacing {sp}");
            assert_eq!(t.mesh.num_faces() % 2, 0, "shape {k} spacing {sp}: T even");
            splits += t.parity_split as usize;
        }
    }
    assert!(splits > 0, "some case needed the extra split");
}

#[test]
fn spacing_follows_the_function() {
    let s = TargetShape::square(100.0).unwrap();
    let sp = |p: DVec2| 0.5 + p.x / 20.0; // 0.5 mm at x=0 to 5.5 mm at x=100
    let t = triangulate(&s, &[], &sp, &TriangulationOptions::default(), &mut Progress::none()).unwrap();
    let m = &t.mesh;
    let mut worst: f64 = 0.0;
    for e in 0..m.num_edges() as u32 {
        if !m.is_boundary_edge(e) {
            continue;
        }
        let (a, b) = m.edge_vertices(e);
        let (pa, pb) = (m.position(a), m.position(b));
        let ratio = pa.distance(pb) / sp(0.5 * (pa + pb));
        worst = worst.max((ratio - 1.0).abs());
    }
    assert!(worst < 0.15, "boundary piece length off the spacing by {worst}");
}

#[test]
fn errors_and_cancel() {
    let s = TargetShape::square(10.0).unwrap();
    let o = TriangulationOptions::default();
    let e = triangulate(&s, &[v(1., 1.), v(2., 2.), v(3., f64::NAN)], &|_| 1.0, &o, &mut Progress::none()).unwrap_err();
    assert!(matches!(&e, Error::NonFinite { argument, .. } if argument == "points[2].y"), "{e}");
    let e = triangulate(&s, &[v(1e300, 1.)], &|_| 1.0, &o, &mut Progress::none()).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { .. }));
    let e = triangulate(&s, &[], &|_| -1.0, &o, &mut Progress::none()).unwrap_err();
    assert!(e.to_string().contains("boundary_spacing"));
    let e = triangulate(&s, &[], &|_| 1.0, &o.with_clearance(-1.0), &mut Progress::none()).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { .. }));
    let mut cb = |f: f64| f < 0.5;
    let e = triangulate(&s, &random_in(&s, 100, 1), &|_| 1.0, &o, &mut Progress::new(&mut cb)).unwrap_err();
    assert_eq!(e, Error::Cancelled);
}

/// Timing against spade's bare bulk_load (run in release):
/// `cargo test --release --test triangulation_corpus -- --ignored --nocapture bench`
#[test]
#[ignore]
fn bench_vs_spade_bulk_load() {
    use spade::{DelaunayTriangulation, Point2, Triangulation as _};
    use std::time::Instant;
    for n in [100_000usize, 1_000_000] {
        let side = 1000.0;
        let s = TargetShape::square(side).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let pts: Vec<DVec2> = (0..n).map(|_| v(rng.random::<f64>() * side, rng.random::<f64>() * side)).collect();
        let spacing = side / (n as f64).sqrt();
        let sp: Vec<Point2<f64>> = pts.iter().map(|p| Point2::new(p.x, p.y)).collect();
        let t0 = Instant::now();
        let d = DelaunayTriangulation::<Point2<f64>>::bulk_load(sp).unwrap();
        let bare = t0.elapsed().as_secs_f64();
        let faces = d.num_inner_faces();
        drop(d);
        let t0 = Instant::now();
        let t = triangulate(&s, &pts, &|_| spacing, &TriangulationOptions::default().with_clearance(0.0), &mut Progress::none()).unwrap();
        let ours = t0.elapsed().as_secs_f64();
        println!(
            "n = {n}: spade bulk_load {:.1} ms ({faces} faces), triangulate {:.1} ms ({} faces), ratio {:.3}",
            bare * 1e3,
            ours * 1e3,
            t.mesh.num_faces(),
            ours / bare
        );
    }
}

#[test]
#[ignore]
/// Diagnostic: spade's order-preserving bulk_load_cdt on unordered points (why we use bulk_load).
fn bench_phases() {
    use spade::{ConstrainedDelaunayTriangulation, Point2};
    use std::time::Instant;
    let n = 1_000_000;
    let side = 1000.0;
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let pts: Vec<Point2<f64>> = (0..n).map(|_| Point2::new(rng.random::<f64>() * side, rng.random::<f64>() * side)).collect();
    let t0 = Instant::now();
    let c = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(pts.clone(), vec![]).unwrap();
    println!("bulk_load_cdt no constraints {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    drop(c);
    let mut v: Vec<Point2<f64>> = Vec::new();
    let k = 4000;
    for i in 0..k {
        v.push(Point2::new(side * i as f64 / k as f64, 0.0));
    }
    for i in 0..k {
        v.push(Point2::new(side, side * i as f64 / k as f64));
    }
    for i in 0..k {
        v.push(Point2::new(side - side * i as f64 / k as f64, side));
    }
    for i in 0..k {
        v.push(Point2::new(0.0, side - side * i as f64 / k as f64));
    }
    let e: Vec<[usize; 2]> = (0..4 * k).map(|i| [i, (i + 1) % (4 * k)]).collect();
    v.extend(pts.iter().copied());
    let t0 = Instant::now();
    let c = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(v.clone(), e.clone()).unwrap();
    println!("bulk_load_cdt ring first {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    drop(c);
    let mut v2: Vec<Point2<f64>> = pts.clone();
    v2.extend(v[..4 * k].iter().copied());
    let e2: Vec<[usize; 2]> = e.iter().map(|[a, b]| [a + n, b + n]).collect();
    let t0 = Instant::now();
    let c = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(v2, e2).unwrap();
    println!("bulk_load_cdt ring last {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    drop(c);
}
