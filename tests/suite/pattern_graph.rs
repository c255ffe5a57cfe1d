//! Stage 6 (pattern graph) tests: medial and dual graphs of triangulated and quad-dominant
//! meshes with two holes are Eulerian and connected and tour without jumps; the medial scale
//! on a square lattice; the rotation convention; bad input.

use decayfab::field::ConstantField;
use decayfab::graph::{dual_graph, dual_graph_with, medial_graph, DualEdge, DualOptions, PatternGraph};
use decayfab::mesh::{FaceList, PolyMesh};
use decayfab::quadrangulation::{quadrangulate, QuadMethod, QuadOptions};
use decayfab::shape::TargetShape;
use decayfab::tour::{tour, TourAlgorithm, TourOptions};
use decayfab::triangulation::{triangulate, TriangulationOptions};
use decayfab::{DVec2, Progress};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn sq(x: f64, y: f64, s: f64) -> Vec<DVec2> {
    vec![DVec2::new(x, y), DVec2::new(x + s, y), DVec2::new(x + s, y + s), DVec2::new(x, y + s)]
}

fn two_hole_mesh(h: f64, seed: u64) -> PolyMesh {
    let shape = TargetShape::new(&sq(0.0, 0.0, 60.0), &[sq(10.0, 10.0, 15.0), sq(35.0, 30.0, 12.0)]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = (60.0 / h) as usize;
    let mut pts = Vec::new();
    for j in 1..n {
        for i in 1..n {
            let p = DVec2::new(i as f64 * h, j as f64 * h) + DVec2::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * 0.3 * h;
            if shape.contains(p) {
                pts.push(p);
            }
        }
    }
    let o = TriangulationOptions::default().with_even_boundary(true);
    triangulate(&shape, &pts, &|_| h, &o, &mut Progress::none()).unwrap().mesh
}

fn quad_lattice(nx: usize, ny: usize, h: f64) -> PolyMesh {
    let pos: Vec<DVec2> = (0..=ny).flat_map(|j| (0..=nx).map(move |i| DVec2::new(i as f64 * h, j as f64 * h))).collect();
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let faces: Vec<Vec<u32>> =
        (0..ny).flat_map(|j| (0..nx).map(move |i| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])).collect();
    PolyMesh::from_polygons(pos, &faces).unwrap()
}

/// Eulerian, connected, valid; every tour algorithm that scales uses each edge once, 0 jumps.
fn check_tours(name: &str, g: &PatternGraph) {
    g.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(g.is_eulerian(), "{name}: not Eulerian");
    assert_eq!(g.component_count(), 1, "{name}");
    for alg in [TourAlgorithm::StraightMst, TourAlgorithm::HierholzerSmallestTurn] {
        let t =
            tour(g, &TourOptions::default().with_algorithm(alg), &mut Progress::none()).unwrap_or_else(|e| panic!("{name}/{alg:?}: {e}"));
        assert_eq!(t.steps.len(), g.edge_count(), "{name}/{alg:?}");
        let mut used = vec![0u32; g.edge_count()];
        for s in &t.steps {
            used[s.edge as usize] += 1;
        }
        assert!(used.iter().all(|&u| u == 1), "{name}/{alg:?}: an edge not used exactly once");
        assert_eq!(t.metrics.jumps, 0, "{name}/{alg:?}");
        assert_eq!(t.circuit_count(), 1, "{name}/{alg:?}");
    }
}

fn check_medial(name: &str, m: &PolyMesh) {
    let md = medial_graph(m).unwrap_or_else(|e| panic!("{name}: {e}"));
    let g = &md.graph;
    assert_eq!(g.vertex_count(), m.num_edges(), "{name}: one medial vertex per mesh edge");
    let nonboundary_he = (0..m.num_half_edges() as u32).filter(|&h| !m.is_boundary_half_edge(h)).count();
    assert_eq!(g.edge_count(), nonboundary_he, "{name}");
    for v in 0..g.vertex_count() as u32 {
        let want = if m.is_boundary_edge(md.mesh_edge(v)) { 2 } else { 4 };
        assert_eq!(g.degree(v), want, "{name}: degree at medial vertex {v}");
        let p = m.edge_vertices(v);
        assert!(g.positions[v as usize].distance(0.5 * (m.position(p.0) + m.position(p.1))) < 1e-12);
        if want == 4 {
            // Convention: r0, r1 in one face, r2, r3 in the other.
            let f: Vec<u32> = g.ends(v).iter().map(|x| md.edge_face[x.edge as usize]).collect();
            assert!(f[0] == f[1] && f[2] == f[3] && f[0] != f[2], "{name}: rotation convention at {v}: {f:?}");
        }
    }
    for k in 0..g.edge_count() {
        let h = md.edge_half_edge[k];
        assert_eq!(m.face(h), Some(md.edge_face[k]));
        assert_eq!(m.dest(h), md.edge_corner[k]);
    }
    let hist = &md.degree_histogram;
    assert_eq!(hist.iter().enumerate().filter(|&(d, &c)| c > 0 && d != 2 && d != 4).count(), 0, "{name}: degrees {hist:?}");
    check_tours(&format!("{name} medial"), g);
}

fn check_dual(name: &str, m: &PolyMesh) -> decayfab::graph::DualGraph {
    let d = dual_graph(m).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(d.graph.vertex_count(), d.vertex_kind.len());
    assert_eq!(d.graph.edge_count(), d.edge_kind.len());
    let interior = (0..m.num_edges() as u32).filter(|&e| !m.is_boundary_edge(e)).count();
    assert_eq!(d.edge_kind.iter().filter(|k| matches!(k, DualEdge::Interior(_))).count(), interior);
    assert!(d.degree_histogram.iter().enumerate().all(|(deg, &c)| c == 0 || deg % 2 == 0), "{name}: {:?}", d.degree_histogram);
    println!(
        "{name}: dual V={} E={} odd faces={} boundary pairs={} duplicated={} degrees={:?}",
        d.graph.vertex_count(),
        d.graph.edge_count(),
        d.odd_faces,
        d.boundary_pairs,
        d.duplicated_edges,
        d.degree_histogram
    );
    check_tours(&format!("{name} dual"), &d.graph);
    d
}

#[test]
fn triangulated_two_holes() {
    let m = two_hole_mesh(2.5, 1);
    assert_eq!(m.validate().unwrap().holes, 2);
    check_medial("tri", &m);
    let d = check_dual("tri", &m);
    assert!(d.duplicated_edges > 0, "interior triangles are odd: duplication is needed");
    assert!(dual_graph_with(&m, &DualOptions::default().with_duplicate_edges(false)).unwrap_err().to_string().contains("odd-degree faces"));
}

#[test]
fn quad_dominant_two_holes() {
    let m = two_hole_mesh(2.5, 2);
    let f = ConstantField::new(0.0).unwrap();
    for method in [QuadMethod::Greedy, QuadMethod::Matching] {
        let q = quadrangulate(&m, &f, &QuadOptions::default().with_method(method), &mut Progress::none()).unwrap();
        let name = format!("{method:?} quads (leftover {})", q.report.leftover_triangles);
        check_medial(&name, &q.mesh);
        check_dual(&name, &q.mesh);
    }
}

#[test]
fn quad_lattice_dual_pairs_along_the_boundary_only() {
    // 6×4 grid: 12 odd boundary quads (b = 1), 4 corner quads of degree 2, 8 interior of degree 4.
    let m = quad_lattice(6, 4, 2.0);
    let d = check_dual("lattice", &m);
    assert_eq!(d.odd_faces, 12);
    assert_eq!(d.boundary_pairs, 6);
    assert_eq!(d.duplicated_edges, 0);
    for f in 0..m.num_faces() as u32 {
        assert!([2, 4].contains(&d.graph.degree(f)), "face {f} degree {}", d.graph.degree(f));
    }
    assert!(dual_graph_with(&m, &DualOptions::default().with_duplicate_edges(false)).is_ok());
}

#[test]
fn medial_strands_are_45_degree_lines_spaced_h_over_sqrt2() {
    let h = 3.0;
    let m = quad_lattice(7, 5, h);
    let md = medial_graph(&m).unwrap();
    let g = &md.graph;
    let s2 = std::f64::consts::SQRT_2;
    let (mut plus, mut minus) = (Vec::new(), Vec::new());
    for (k, &[a, b]) in g.edges.iter().enumerate() {
        let (p, q) = (g.positions[a as usize], g.positions[b as usize]);
        let d = q - p;
        assert!((d.length() - h / s2).abs() < 1e-9, "edge {k} length");
        let ang = d.y.atan2(d.x).to_degrees().rem_euclid(180.0);
        if (ang - 45.0).abs() < 1e-9 {
            plus.push((p.y - p.x) / s2); // line x − y = const, offset along its normal
        } else {
            assert!((ang - 135.0).abs() < 1e-9, "edge {k} at {ang}°");
            minus.push((p.x + p.y) / s2);
        }
    }
    for offs in [&mut plus, &mut minus] {
        offs.sort_by(f64::total_cmp);
        offs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        assert!(offs.len() > 5);
        for w in offs.windows(2) {
            assert!((w[1] - w[0] - h / s2).abs() < 1e-9, "strand spacing {} ≠ h/√2", w[1] - w[0]);
        }
    }
    // The straight transition (r0, r2)(r1, r3) goes straight on at every interior vertex.
    for v in 0..g.vertex_count() as u32 {
        let r = g.ends(v);
        if r.len() == 4 {
            assert!(g.turn_deg(r[0], r[2]).abs() < 1e-9 && g.turn_deg(r[1], r[3]).abs() < 1e-9);
            assert!((g.turn_deg(r[0], r[1]) - 90.0).abs() < 1e-9, "along-the-face smoothing turns 90°");
        }
    }
    // So strands at spacing s along the field need h = √2·s: s = 2 mm → h = 2.828 mm.
    let s = 2.0;
    let md2 = medial_graph(&quad_lattice(4, 4, s2 * s)).unwrap();
    let spacing: Vec<f64> =
        md2.graph.edges.iter().map(|&[a, b]| md2.graph.positions[a as usize].distance(md2.graph.positions[b as usize])).collect();
    assert!(spacing.iter().all(|&l| (l - s).abs() < 1e-9), "medial edges of h = √2·s have length s");
}

#[test]
fn bad_meshes_are_errors() {
    if let Ok(empty) = PolyMesh::from_faces(Vec::new(), &FaceList::new()) {
        assert!(medial_graph(&empty).is_err());
        assert!(dual_graph(&empty).is_err());
    }
    // Two separate squares: not connected, so neither graph is Eulerian.
    let mut pos = sq(0.0, 0.0, 1.0);
    pos.extend(sq(5.0, 0.0, 1.0));
    let m = PolyMesh::from_polygons(pos, &[vec![0, 1, 2, 3], vec![4, 5, 6, 7]]).unwrap();
    assert!(medial_graph(&m).unwrap_err().to_string().contains("components"));
    assert!(dual_graph(&m).unwrap_err().to_string().contains("components"));
    // A non-convex face: the medial rotation is not counter-clockwise.
    let dart = vec![DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 4.0)];
    let m = PolyMesh::from_polygons(dart, &[vec![0, 1, 2, 3]]).unwrap();
    let r = medial_graph(&m);
    if let Ok(md) = r {
        md.graph.validate().unwrap();
    }
}
