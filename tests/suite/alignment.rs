//! Stage 4b — alignment: LBG meshes of the paper's 150 mm square (and a square with holes)
//! aligned to constant fields; invariants (validity, orientation, boundary, corners), measured
//! alignment and spacing, determinism, cancellation, option errors; the PolyMesh ⇄ field adapter.

use decayfab::alignment::{align, AlignOptions, Alignment, FieldSmoothing, RelocationRule};
use decayfab::dithering::{dither, CountMode, DitherOptions, MeshKind};
use decayfab::field::*;
use decayfab::mapping::{MaterialDensity, StrandFamilies};
use decayfab::mesh::PolyMesh;
use decayfab::shape::TargetShape;
use decayfab::triangulation::{triangulate, TriangulationOptions};
use decayfab::{DVec2, Error, Progress};
use std::sync::Arc;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// LBG points with uniform density, `count` of them, triangulated in `shape`; returns the mesh and
/// the equilateral edge length of that point density (the target spacing, mm).
fn lbg_mesh(shape: &TargetShape, count: usize) -> (PolyMesh, f64) {
    let m = MaterialDensity::new(Arc::new(|_: DVec2| 0.5), 2.0, 10.0, StrandFamilies::Two).unwrap();
    let o = DitherOptions::default().count(CountMode::Count(count)).mesh(MeshKind::Triangle).seed(5);
    let st = dither(shape, &m, &o, &mut Progress::none()).unwrap();
    let n = st.points.len() as f64 / shape.area();
    // Equilateral triangles: n = 2 / (√3 a²).
    let a = (2.0 / (3f64.sqrt() * n)).sqrt();
    let t = triangulate(shape, &st.points, &|_| a, &TriangulationOptions::default(), &mut Progress::none()).unwrap();
    (t.mesh, a)
}

fn run(mesh: &PolyMesh, shape: &TargetShape, field: &dyn DirectionField, a: f64, o: &AlignOptions) -> Alignment {
    align(mesh, shape, field, &|_| a, o, &mut Progress::none()).unwrap()
}

/// Invariants every output must satisfy.
fn check_invariants(input: &PolyMesh, out: &Alignment, shape: &TargetShape) {
    let m = &out.mesh;
    let r = m.validate().unwrap();
    let r0 = input.validate().unwrap();
    assert_eq!((r.vertices, r.faces, r.edges, r.boundary_loops), (r0.vertices, r0.faces, r0.edges, r0.boundary_loops));
    for f in 0..m.num_faces() as u32 {
        assert!(m.face_area(f) > 0.0, "face {f} inverted or degenerate");
    }
    let corners: Vec<DVec2> = (0..shape.ring_count()).flat_map(|r| shape.ring(r).to_vec()).collect();
    for vtx in 0..m.num_vertices() as u32 {
        let (p0, p) = (input.position(vtx), m.position(vtx));
        assert!(shape.signed_distance(p) <= 1e-9, "vertex {vtx} left the shape: {p}");
        if input.is_boundary_vertex(vtx) {
            assert!(m.is_boundary_vertex(vtx));
            let b0 = shape.closest_boundary_point(p0);
            let b = shape.closest_boundary_point(p);
            assert!(b.distance <= 1e-9, "boundary vertex {vtx} is {} mm off the boundary", b.distance);
            assert_eq!(b.edge.ring, b0.edge.ring, "boundary vertex {vtx} changed rings");
            if corners.iter().any(|c| (*c - p0).length() < 1e-12) {
                assert_eq!(p, p0, "corner vertex {vtx} moved");
            }
        }
    }
}

fn below_10(h: &[u64]) -> f64 {
    // 9 bins of 5°: the first two hold [0°, 10°).
    (h[0] + h[1]) as f64 / h.iter().sum::<u64>() as f64
}

#[test]
fn constant_fields_on_the_square() {
    let shape = TargetShape::square(150.0).unwrap();
    let (mesh, a) = lbg_mesh(&shape, 3000);
    for angle_deg in [0.0, 30.0] {
        let field = ConstantField::new(angle_deg).unwrap();
        let t = std::time::Instant::now();
        let out = run(&mesh, &shape, &field, a, &AlignOptions::default());
        let r = &out.report;
        let (b, f) = (&r.before, &r.after);
        eprintln!(
            "{angle_deg}°: V={} a={a:.3} mm, {:.0} ms; mean δ {:.2}° → {:.2}°, length-weighted {:.2}° → {:.2}°, two-best {:.2}° → {:.2}°, \
             <10° {:.3} → {:.3}, hist {:?} → {:?}, flips {}, rejected {}, shortened {}, spacing err {:.3} → {:.3} (arms {:.3} → {:.3})",
            mesh.num_vertices(),
            t.elapsed().as_secs_f64() * 1e3,
            b.mean_deviation_deg,
            f.mean_deviation_deg,
            b.length_weighted_mean_deviation_deg,
            f.length_weighted_mean_deviation_deg,
            b.mean_two_best_deviation_deg,
            f.mean_two_best_deviation_deg,
            b.fraction_below_10_deg,
            f.fraction_below_10_deg,
            b.histogram_deg,
            f.histogram_deg,
            r.flips,
            r.moves_rejected,
            r.moves_shortened,
            b.spacing_error,
            f.spacing_error,
            b.spacing_error_arms,
            f.spacing_error_arms,
        );
        check_invariants(&mesh, &out, &shape);
        assert!(r.singularities.is_empty(), "a constant field has no singularities");
        assert!(b.mean_two_best_deviation_deg >= 2.0 * f.mean_two_best_deviation_deg, "two-best δ must drop ≥ 2×");
        assert!(b.mean_deviation_deg >= 1.2 * f.mean_deviation_deg, "all-edge mean δ must drop ≥ 1.2×");
        assert!(f.fraction_below_10_deg >= 1.8 * b.fraction_below_10_deg);
        assert!(below_10(&f.histogram_deg) > below_10(&b.histogram_deg) + 0.2);
        assert!(r.flips > 0);
        // Spacing: diagonals of an aligned triangle mesh are √2 long, so the all-edge error rises
        // a little by construction; the quad sides to be (δ ≤ 22.5°) must stay close.
        assert!(f.spacing_error <= b.spacing_error + 0.1, "spacing error {} → {}", b.spacing_error, f.spacing_error);
        assert!(
            f.spacing_error_arms <= b.spacing_error_arms + 0.05,
            "arm spacing error {} → {}",
            b.spacing_error_arms,
            f.spacing_error_arms
        );
    }
}

#[test]
fn holes_keep_their_rings() {
    let hole1 = vec![v(30.0, 30.0), v(60.0, 30.0), v(60.0, 60.0), v(30.0, 60.0)];
    let hole2 = decayfab::shape::circle_ring(v(100.0, 95.0), 20.0, 40);
    let shape = TargetShape::new(&[v(0.0, 0.0), v(150.0, 0.0), v(150.0, 150.0), v(0.0, 150.0)], &[hole1, hole2]).unwrap();
    let (mesh, a) = lbg_mesh(&shape, 2000);
    let field = ConstantField::new(15.0).unwrap();
    let out = run(&mesh, &shape, &field, a, &AlignOptions::default().iterations(15));
    check_invariants(&mesh, &out, &shape);
    let moved_on_holes = (0..mesh.num_vertices() as u32)
        .filter(|&i| mesh.is_boundary_vertex(i) && shape.closest_boundary_point(mesh.position(i)).edge.ring > 0)
        .filter(|&i| out.mesh.position(i) != mesh.position(i))
        .count();
    let r = &out.report;
    eprintln!(
        "holes: V={} two-best {:.2}° → {:.2}°, mean {:.2}° → {:.2}°, hole boundary vertices moved {moved_on_holes}, fixed {}",
        mesh.num_vertices(),
        r.before.mean_two_best_deviation_deg,
        r.after.mean_two_best_deviation_deg,
        r.before.mean_deviation_deg,
        r.after.mean_deviation_deg,
        r.fixed_vertices
    );
    assert!(moved_on_holes > 0, "hole boundary vertices should slide, not just stay");
    assert!(r.after.mean_two_best_deviation_deg < 0.6 * r.before.mean_two_best_deviation_deg);
    assert_eq!(out.mesh.validate().unwrap().holes, 2);
}

#[test]
fn deterministic_and_cancellable() {
    let shape = TargetShape::square(150.0).unwrap();
    let (mesh, a) = lbg_mesh(&shape, 800);
    let field = RadialField::new(v(75.0, 75.0)).unwrap();
    let o = AlignOptions::default().iterations(8);
    let a1 = run(&mesh, &shape, &field, a, &o);
    let a2 = run(&mesh, &shape, &field, a, &o);
    assert_eq!(a1.mesh, a2.mesh);
    assert_eq!(a1.report, a2.report);
    // Run on a one-thread pool: same result (proposals are Jacobi, applied in index order).
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let a3 = pool.install(|| run(&mesh, &shape, &field, a, &o));
    assert_eq!(a1.mesh, a3.mesh);
    assert!(!a1.report.singularities.is_empty(), "a radial field has a singularity at its centre");
    let mut calls = 0;
    let mut cb = |_: f64| {
        calls += 1;
        calls < 4
    };
    let e = align(&mesh, &shape, &field, &|_| a, &o, &mut Progress::new(&mut cb)).unwrap_err();
    assert_eq!(e, Error::Cancelled);
    // As-is field, no flips, zero iterations: nothing moves.
    let z = run(&mesh, &shape, &field, a, &AlignOptions::default().iterations(0).field(FieldSmoothing::AsIs));
    assert_eq!(z.mesh.positions(), mesh.positions());
    assert_eq!(z.report.before, z.report.after);
    let lkh = run(&mesh, &shape, &field, a, &o.rule(RelocationRule::Lkh));
    assert_eq!(lkh.mesh, a1.mesh, "uniform spacing: both rules agree");
}

#[test]
fn bad_inputs_are_errors() {
    let shape = TargetShape::square(150.0).unwrap();
    let (mesh, a) = lbg_mesh(&shape, 200);
    let field = ConstantField::new(0.0).unwrap();
    let err = |o: AlignOptions| align(&mesh, &shape, &field, &|_| a, &o, &mut Progress::none()).unwrap_err();
    let d = AlignOptions::default;
    let names = |e: &Error| match e {
        Error::InvalidArgument { argument, .. } | Error::NonFinite { argument, .. } | Error::OutOfRange { argument, .. } => {
            argument.clone()
        }
        other => panic!("unexpected {other:?}"),
    };
    assert_eq!(names(&err(d().lambda(f64::NAN))), "lambda");
    assert_eq!(names(&err(d().lambda(0.0))), "lambda");
    assert_eq!(names(&err(d().alpha_start(-0.1))), "alpha_start");
    assert_eq!(names(&err(d().beta_end(2.0))), "beta_end");
    assert_eq!(names(&err(d().alpha_start(0.9).beta_start(0.5))), "beta_start");
    assert_eq!(names(&err(d().flip_min_gain_deg(-1.0))), "flip_min_gain_deg");
    assert_eq!(names(&err(d().flip_max_length(f64::INFINITY))), "flip_max_length");
    assert_eq!(names(&err(d().min_quality(1.0))), "min_quality");
    assert_eq!(names(&err(d().histogram_bins(0))), "histogram_bins");
    assert_eq!(names(&err(d().iterations(1_000_000))), "iterations");
    assert_eq!(names(&err(d().field(FieldSmoothing::Smooth(CrossFieldOptions::default().smoothness(-1.0))))), "field.smoothness");
    let e = align(&mesh, &shape, &field, &|_| -1.0, &d(), &mut Progress::none()).unwrap_err();
    assert_eq!(names(&e), "target_spacing");
    let e = align(&mesh, &shape, &field, &|_| f64::NAN, &d(), &mut Progress::none()).unwrap_err();
    assert_eq!(names(&e), "target_spacing");
    let quad = PolyMesh::from_polygons(vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)], &[vec![0, 1, 2, 3]]).unwrap();
    let e = align(&quad, &shape, &field, &|_| 1.0, &d(), &mut Progress::none()).unwrap_err();
    assert_eq!(names(&e), "mesh");
}

/// n × n grid of unit cells split into CCW triangles with alternating diagonals.
fn grid(n: u32) -> PolyMesh {
    decayfab::samples::triangulated_lattice(n as usize, n as usize, 1.0).unwrap()
}

#[test]
fn adapter_and_sampler() {
    let mesh = grid(6);
    let field = RadialField::new(v(2.5, 3.5)).unwrap();
    // By hand: CSR from the face loops.
    let mut offsets = vec![0u32];
    let mut verts = Vec::new();
    for f in 0..mesh.num_faces() as u32 {
        verts.extend(mesh.face_vertices(f));
        offsets.push(verts.len() as u32);
    }
    let o = CrossFieldOptions::default();
    let by_hand = smooth_cross_field(FaceMesh::new(mesh.positions(), &offsets, &verts), &field, &o, &mut Progress::none()).unwrap();
    let faces = PolyMeshFaces::from(&mesh);
    let adapted = smooth_cross_field(faces.view(), &field, &o, &mut Progress::none()).unwrap();
    assert_eq!(by_hand, adapted);

    let s = CrossFieldSampler::new(&mesh, &adapted.angles_rad).unwrap();
    for (i, &p) in mesh.positions().iter().enumerate() {
        let d = angle_deviation_rad(s.angle_rad(p), adapted.angles_rad[i]);
        assert!(d < 1e-9, "vertex {i}: sampler {} vs {}", s.angle_rad(p), adapted.angles_rad[i]);
        assert!((s.confidence(p) - 1.0).abs() < 1e-9);
    }
    // Inside a triangle: the barycentric blend of e^{4iθ}.
    let (a, b, c) = (mesh.position(0), mesh.position(1), mesh.position(8));
    let w = [0.2, 0.3, 0.5];
    let p = w[0] * a + w[1] * b + w[2] * c;
    let z: DVec2 = [0usize, 1, 8].iter().zip(w).map(|(&i, wi)| wi * cross_to_complex(adapted.angles_rad[i])).sum();
    assert!(angle_deviation_rad(s.angle_rad(p), complex_to_cross(z)) < 1e-9);
    assert!((s.confidence(p) - z.length()).abs() < 1e-9);
    // Outside: nearest vertex.
    assert_eq!(s.nearest_vertex(v(-5.0, 2.2)), 2 * 7);
    assert!(angle_deviation_rad(s.angle_rad(v(-5.0, 2.2)), adapted.angles_rad[14]) < 1e-12);
    assert!(angle_deviation_rad(s.angle_rad(v(100.0, 100.0)), adapted.angles_rad[48]) < 1e-12);
    // A constant input field comes back unchanged anywhere inside.
    let k = CrossFieldSampler::new(&mesh, &vec![0.3; mesh.num_vertices()]).unwrap();
    assert!((k.angle_rad(v(3.3, 1.7)) - 0.3).abs() < 1e-12);
    assert!(CrossFieldSampler::new(&mesh, &[0.0]).is_err());
    assert!(CrossFieldSampler::new(&mesh, &vec![f64::NAN; 49]).is_err());
}

#[test]
#[ignore]
fn explore() {
    let shape = TargetShape::square(150.0).unwrap();
    let (mesh, a) = lbg_mesh(&shape, 3000);
    let field = ConstantField::new(30.0).unwrap();
    for (bs, be, q, flips) in [
        (0.0, 0.2, 0.1, true),
        (0.0, 0.2, 0.2, true),
        (0.2, 0.2, 0.1, true),
        (0.2, 0.2, 0.2, true),
        (0.4, 0.4, 0.2, true),
        (0.0, 0.2, 0.1, false),
    ] {
        let o = AlignOptions::default().beta_start(bs).beta_end(be).min_quality(q).flips(flips);
        let out = run(&mesh, &shape, &field, a, &o);
        let (b, f) = (&out.report.before, &out.report.after);
        eprintln!("β {bs}->{be} q {q} flips {flips}: mean {:.2}->{:.2} two-best {:.2}->{:.2} <10 {:.3}->{:.3} sp {:.3}->{:.3} arms {:.3}->{:.3} flips {} rej {}",
            b.mean_deviation_deg, f.mean_deviation_deg, b.mean_two_best_deviation_deg, f.mean_two_best_deviation_deg,
            b.fraction_below_10_deg, f.fraction_below_10_deg, b.spacing_error, f.spacing_error, b.spacing_error_arms, f.spacing_error_arms, out.report.flips, out.report.moves_rejected);
    }
}

/// Timing at ~10k and ~100k vertices: `cargo test --release --test alignment -- --ignored timing --nocapture`.
#[test]
#[ignore]
fn timing() {
    let shape = TargetShape::square(150.0).unwrap();
    for count in [10_000, 100_000] {
        let (mesh, a) = lbg_mesh(&shape, count);
        let field = ConstantField::new(30.0).unwrap();
        let t = std::time::Instant::now();
        let out = run(&mesh, &shape, &field, a, &AlignOptions::default());
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let r = &out.report;
        eprintln!(
            "timing V={}: {ms:.0} ms; two-best {:.2}° → {:.2}°, mean {:.2}° → {:.2}°, <10° {:.3} → {:.3}, flips {}, spacing {:.3} → {:.3}",
            mesh.num_vertices(),
            r.before.mean_two_best_deviation_deg,
            r.after.mean_two_best_deviation_deg,
            r.before.mean_deviation_deg,
            r.after.mean_deviation_deg,
            r.before.fraction_below_10_deg,
            r.after.fraction_below_10_deg,
            r.flips,
            r.before.spacing_error,
            r.after.spacing_error
        );
    }
}
