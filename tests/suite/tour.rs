//! Stage 7 tests: every algorithm on a corpus of hand-built pattern graphs (medial graphs of
//! regular, jittered, holed and triangle-split grids, small nasty graphs), invariants of the
//! walk, metric claims, and the error paths.

use decayfab::graph::PatternGraph;
use decayfab::tour::{tour, DirectedEdge, Tour, TourAlgorithm, TourOptions};
use decayfab::{DVec2, Error, Progress};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

const ALL: [TourAlgorithm; 5] = [
    TourAlgorithm::Hierholzer,
    TourAlgorithm::HierholzerSmallestTurn,
    TourAlgorithm::FleurySmallestTurn,
    TourAlgorithm::StraightMst,
    TourAlgorithm::NoncrossingMst,
];
const PAPER: [TourAlgorithm; 3] = [TourAlgorithm::Hierholzer, TourAlgorithm::HierholzerSmallestTurn, TourAlgorithm::FleurySmallestTurn];

/// Medial graph of a polygon mesh: a vertex at each mesh-edge midpoint, and for each face the
/// cycle through its edge midpoints. Vertex ids follow first appearance in face order.
fn medial(points: &[DVec2], faces: &[Vec<u32>]) -> PatternGraph {
    let mut id: HashMap<(u32, u32), u32> = HashMap::new();
    let mut pos = Vec::new();
    let mut edges = Vec::new();
    for f in faces {
        let mids: Vec<u32> = (0..f.len())
            .map(|i| {
                let (a, b) = (f[i], f[(i + 1) % f.len()]);
                *id.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push((points[a as usize] + points[b as usize]) * 0.5);
                    pos.len() as u32 - 1
                })
            })
            .collect();
        for i in 0..mids.len() {
            edges.push([mids[i], mids[(i + 1) % mids.len()]]);
        }
    }
    let g = PatternGraph::from_edges(pos, edges).unwrap();
    g.validate().unwrap();
    g
}

/// Options for a grid of `nx × ny` squares of size `h`.
struct Grid {
    nx: usize,
    ny: usize,
    h: f64,
    jitter: f64,
    /// Squares [x0, x1) × [y0, y1) removed.
    hole: Option<[usize; 4]>,
    /// Probability of splitting a square into two triangles along a random diagonal.
    split: f64,
    seed: u64,
    origin: DVec2,
}

impl Grid {
    fn new(nx: usize, ny: usize) -> Grid {
        Grid { nx, ny, h: 1.0, jitter: 0.0, hole: None, split: 0.0, seed: 1, origin: DVec2::ZERO }
    }
    fn faces(&self) -> (Vec<DVec2>, Vec<Vec<u32>>) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut pts = Vec::new();
        for j in 0..=self.ny {
            for i in 0..=self.nx {
                let d = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * self.jitter * self.h;
                pts.push(self.origin + DVec2::new(i as f64, j as f64) * self.h + d);
            }
        }
        let at = |i: usize, j: usize| (j * (self.nx + 1) + i) as u32;
        let mut faces = Vec::new();
        for j in 0..self.ny {
            for i in 0..self.nx {
                if let Some([x0, x1, y0, y1]) = self.hole {
                    if (x0..x1).contains(&i) && (y0..y1).contains(&j) {
                        continue;
                    }
                }
                let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                if self.split > 0.0 && rng.random_bool(self.split) {
                    if rng.random_bool(0.5) {
                        faces.push(vec![q[0], q[1], q[2]]);
                        faces.push(vec![q[0], q[2], q[3]]);
                    } else {
                        faces.push(vec![q[0], q[1], q[3]]);
                        faces.push(vec![q[1], q[2], q[3]]);
                    }
                } else {
                    faces.push(q.to_vec());
                }
            }
        }
        (pts, faces)
    }
    fn medial(&self) -> PatternGraph {
        let (p, f) = self.faces();
        medial(&p, &f)
    }
}

fn union(a: &PatternGraph, b: &PatternGraph) -> PatternGraph {
    let n = a.vertex_count() as u32;
    let pos = a.positions.iter().chain(&b.positions).copied().collect();
    let edges = a.edges.iter().copied().chain(b.edges.iter().map(|&[x, y]| [x + n, y + n])).collect();
    PatternGraph::from_edges(pos, edges).unwrap()
}

/// Small nasty graphs: a triangle, a digon (two parallel edges), four parallel edges, a
/// windmill of three triangles (one degree-6 vertex), a coprime 7 × 5 grid.
fn small_corpus() -> Vec<(&'static str, PatternGraph)> {
    let tri = PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::X, DVec2::Y], vec![[0, 1], [1, 2], [2, 0]]).unwrap();
    let digon = PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::X], vec![[0, 1], [1, 0]]).unwrap();
    let quad = PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::X], vec![[0, 1], [1, 0], [0, 1], [1, 0]]).unwrap();
    let mut wp = vec![DVec2::ZERO];
    let mut we = Vec::new();
    for k in 0..3 {
        let a = k as f64 * std::f64::consts::TAU / 3.0;
        wp.push(DVec2::from_angle(a));
        wp.push(DVec2::from_angle(a + 0.8));
        let (p, q) = (1 + 2 * k as u32, 2 + 2 * k as u32);
        we.extend([[0, p], [p, q], [q, 0]]);
    }
    let windmill = PatternGraph::from_edges(wp, we).unwrap();
    vec![("triangle", tri), ("digon", digon), ("parallel4", quad), ("windmill", windmill), ("grid7x5", Grid::new(7, 5).medial())]
}

/// Large graphs on which straight_mst must come within 0.5° of LB.
fn large_corpus() -> Vec<(&'static str, PatternGraph)> {
    vec![
        ("grid100", Grid::new(100, 100).medial()),
        ("jitter100", Grid { jitter: 0.2, seed: 7, ..Grid::new(100, 100) }.medial()),
        ("hole100", Grid { jitter: 0.1, hole: Some([30, 60, 40, 70]), seed: 3, ..Grid::new(100, 100) }.medial()),
        ("split100", Grid { jitter: 0.15, split: 0.3, seed: 11, ..Grid::new(100, 100) }.medial()),
    ]
}

fn run(g: &PatternGraph, a: TourAlgorithm) -> Tour {
    tour(g, &TourOptions::default().with_algorithm(a), &mut Progress::none()).unwrap()
}

/// Every edge once, consecutive traversals share their vertex, every circuit closed,
/// vertices[] agrees with steps[], and one circuit per component.
fn check_walk(g: &PatternGraph, t: &Tour, name: &str) {
    let mut used = vec![0u32; g.edge_count()];
    assert_eq!(t.steps.len(), g.edge_count(), "{name}");
    assert_eq!(t.vertices.len(), g.edge_count(), "{name}");
    for c in 0..t.circuit_count() {
        let steps = t.circuit(c);
        assert!(!steps.is_empty(), "{name}: empty circuit");
        for (i, s) in steps.iter().enumerate() {
            used[s.edge as usize] += 1;
            assert_eq!(t.vertices[t.circuit_offsets[c] as usize + i], s.from(g), "{name}");
            let next = steps[(i + 1) % steps.len()];
            assert_eq!(s.to(g), next.from(g), "{name}: circuit {c} breaks after step {i}");
        }
        let cv = t.closed_vertices(c);
        assert_eq!(cv.first(), cv.last(), "{name}: circuit {c} not closed");
    }
    assert!(used.iter().all(|&u| u == 1), "{name}: an edge is not used exactly once");
    assert_eq!(t.circuit_count(), g.component_count(), "{name}");
    assert_eq!(t.metrics.jumps, g.component_count() - 1, "{name}");
    assert_eq!(t.metrics.transitions, g.edge_count(), "{name}");
    assert!(t.metrics.gap_deg >= -1e-9, "{name}: below the lower bound");
}

#[test]
fn every_algorithm_yields_a_valid_closed_walk_on_every_graph() {
    let mut corpus = small_corpus();
    corpus.push(("jitter12", Grid { jitter: 0.25, seed: 5, ..Grid::new(12, 9) }.medial()));
    corpus.push(("hole12", Grid { hole: Some([4, 8, 3, 6]), ..Grid::new(12, 10) }.medial()));
    corpus.push(("split12", Grid { jitter: 0.1, split: 0.5, seed: 9, ..Grid::new(12, 12) }.medial()));
    corpus.push(("tiny_mm", Grid { h: 1e-3, jitter: 0.2, ..Grid::new(6, 6) }.medial()));
    corpus.push(("huge_mm", Grid { h: 1e4, origin: DVec2::splat(1e6), ..Grid::new(6, 6) }.medial()));
    for (name, g) in &corpus {
        assert!(g.is_eulerian(), "{name}");
        for a in ALL {
            let t = run(g, a);
            check_walk(g, &t, &format!("{name}/{a:?}"));
            assert_eq!(t.metrics.jumps, 0, "{name}/{a:?}");
        }
        let nc = run(g, TourAlgorithm::NoncrossingMst);
        if g.degree_histogram().len() <= 5 {
            assert_eq!(nc.metrics.self_crossings, 0, "{name}");
        }
        let sm = run(g, TourAlgorithm::StraightMst).metrics.average_turn_deg;
        for a in PAPER {
            let other = run(g, a).metrics.average_turn_deg;
            assert!(sm <= other + 1e-9, "{name}: straight_mst {sm} worse than {a:?} {other}");
        }
    }
}

#[test]
fn large_graphs_straight_mst_beats_the_paper_and_is_near_the_lower_bound() {
    for (name, g) in large_corpus() {
        let mut rows = Vec::new();
        let sm = run(&g, TourAlgorithm::StraightMst);
        for a in ALL {
            let t = if a == TourAlgorithm::StraightMst { sm.clone() } else { run(&g, a) };
            check_walk(&g, &t, &format!("{name}/{a:?}"));
            assert_eq!(t.metrics.jumps, 0);
            if PAPER.contains(&a) {
                assert!(sm.metrics.average_turn_deg <= t.metrics.average_turn_deg, "{name}: {a:?} beats straight_mst");
            }
            if a == TourAlgorithm::NoncrossingMst {
                assert_eq!(t.metrics.self_crossings, 0, "{name}");
            }
            let m = &t.metrics;
            rows.push(format!(
                "{name:10} {a:24?} avg {:7.3} max {:7.2} LB {:7.3} gap {:7.3} cross {:6} E {}",
                m.average_turn_deg, m.max_turn_deg, m.lower_bound_deg, m.gap_deg, m.self_crossings, m.edges
            ));
        }
        println!("{}", rows.join("\n"));
        assert!(sm.metrics.gap_deg < 0.5, "{name}: straight_mst gap {} ≥ 0.5°", sm.metrics.gap_deg);
    }
}

/// k × k squares: 2k(k−1) interior medial vertices (straight: 0°), 4k rim vertices (forced 90°),
/// 4k² transitions, k straight strands (gcd(k, k)); each of the k − 1 switches costs 180° (two
/// 90° turns instead of two 0°). Average = (360k + 180(k−1)) / 4k² and LB = 90/k.
#[test]
fn regular_grid_straight_mst_matches_the_analytic_value() {
    for k in [5usize, 20, 60] {
        let g = Grid::new(k, k).medial();
        let t = run(&g, TourAlgorithm::StraightMst);
        let kf = k as f64;
        let expect = (360.0 * kf + 180.0 * (kf - 1.0)) / (4.0 * kf * kf);
        assert!((t.metrics.average_turn_deg - expect).abs() < 1e-9, "k = {k}: {} vs {expect}", t.metrics.average_turn_deg);
        assert!((t.metrics.lower_bound_deg - 90.0 / kf).abs() < 1e-9);
        assert!((t.metrics.max_turn_deg - 90.0).abs() < 1e-9);
        assert_eq!(t.metrics.self_crossings, 2 * k * (k - 1) - (k - 1), "straight everywhere but the switches");
    }
    // Coprime sides: one straight strand, no switch, the lower bound exactly.
    let t = run(&Grid::new(7, 5).medial(), TourAlgorithm::StraightMst);
    assert!(t.metrics.gap_deg.abs() < 1e-9);
}

#[test]
fn odd_degree_is_rejected_naming_the_vertex() {
    let p = vec![DVec2::ZERO, DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y];
    let g = PatternGraph::from_edges(p, vec![[0, 3], [1, 0], [0, 2], [4, 0], [1, 2], [2, 3], [3, 4], [4, 1]]).unwrap();
    for a in ALL {
        let e = tour(&g, &TourOptions::default().with_algorithm(a), &mut Progress::none()).unwrap_err();
        assert!(matches!(e, Error::InvalidArgument { .. }));
        assert!(e.to_string().contains("vertex 1 has odd degree 3"), "{e}");
    }
    let path = PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::X], vec![[0, 1]]).unwrap();
    assert!(tour(&path, &TourOptions::default(), &mut Progress::none()).unwrap_err().to_string().contains("vertex 0 has odd degree 1"));
}

#[test]
fn disconnected_graph_gives_two_circuits_and_one_jump() {
    let a = Grid { jitter: 0.1, ..Grid::new(8, 8) }.medial();
    let b = Grid { origin: DVec2::new(20.0, 0.0), ..Grid::new(5, 6) }.medial();
    let g = union(&a, &b);
    assert_eq!(g.component_count(), 2);
    for alg in ALL {
        let t = run(&g, alg);
        check_walk(&g, &t, &format!("{alg:?}"));
        assert_eq!(t.metrics.jumps, 1);
        assert_eq!(t.metrics.components, 2);
        assert_eq!(t.circuit_count(), 2);
        assert!(t.metrics.jump_length_mm > 10.0, "the jump crosses the 12 mm gap");
        // The first circuit is in the component of the default start (nearest the origin).
        assert!(t.circuit(0).iter().all(|s| (s.edge as usize) < a.edge_count()));
    }
}

#[test]
fn output_is_deterministic() {
    let g = Grid { jitter: 0.2, split: 0.3, seed: 4, ..Grid::new(30, 25) }.medial();
    for a in ALL {
        let t1 = run(&g, a);
        let t2 = run(&g, a);
        assert_eq!(t1, t2, "{a:?}");
        let g2 = g.clone();
        assert_eq!(run(&g2, a), t1);
    }
}

#[test]
fn cancellation_returns_cancelled() {
    let g = Grid::new(40, 40).medial();
    for a in ALL {
        let mut cb = |_f: f64| false;
        let r = tour(&g, &TourOptions::default().with_algorithm(a), &mut Progress::new(&mut cb));
        assert_eq!(r.unwrap_err(), Error::Cancelled);
        // Cancel midway: the first report passes, a later one stops.
        let mut calls = 0;
        let mut cb2 = |_f: f64| {
            calls += 1;
            calls < 2
        };
        let r = tour(&g, &TourOptions::default().with_algorithm(a), &mut Progress::new(&mut cb2));
        assert_eq!(r.unwrap_err(), Error::Cancelled, "{a:?}");
    }
    let mut seen = Vec::new();
    let mut cb = |f: f64| {
        seen.push(f);
        true
    };
    tour(&g, &TourOptions::default().with_algorithm(TourAlgorithm::FleurySmallestTurn), &mut Progress::new(&mut cb)).unwrap();
    assert!(seen.windows(2).all(|w| w[0] <= w[1]) && *seen.last().unwrap() == 1.0);
}

#[test]
fn start_options_are_honoured_and_checked() {
    let g = Grid { jitter: 0.1, ..Grid::new(10, 10) }.medial();
    let start = DirectedEdge { edge: 57, forward: false };
    for a in ALL {
        let t = tour(&g, &TourOptions::default().with_algorithm(a).with_start_edge(start), &mut Progress::none()).unwrap();
        assert_eq!(t.steps[0], start, "{a:?}");
        check_walk(&g, &t, "start edge");
        let v = g.edges[100][1];
        let t = tour(&g, &TourOptions::default().with_algorithm(a).with_start_vertex(v), &mut Progress::none()).unwrap();
        assert_eq!(t.vertices[0], v);
    }
    // Default start: the vertex nearest the bbox min corner.
    let t = run(&g, TourAlgorithm::StraightMst);
    let min = g.positions.iter().fold(DVec2::splat(f64::INFINITY), |a, &b| a.min(b));
    let best = (0..g.vertex_count()).min_by(|&a, &b| g.positions[a].distance(min).total_cmp(&g.positions[b].distance(min))).unwrap();
    assert_eq!(t.vertices[0] as usize, best);
    let bad = TourOptions::default().with_start_vertex(start.to(&g)).with_start_edge(start);
    assert!(matches!(tour(&g, &bad, &mut Progress::none()), Err(Error::InvalidArgument { .. })));
    assert!(tour(&g, &TourOptions::default().with_start_vertex(1_000_000), &mut Progress::none()).is_err());
    assert!(
        tour(&g, &TourOptions::default().with_start_edge(DirectedEdge { edge: 1_000_000, forward: true }), &mut Progress::none()).is_err()
    );
}

#[test]
fn fleury_edge_limit_is_enforced() {
    let g = Grid::new(10, 10).medial();
    let o = TourOptions::default().with_algorithm(TourAlgorithm::FleurySmallestTurn).with_fleury_max_edges(100);
    assert!(matches!(tour(&g, &o, &mut Progress::none()), Err(Error::OutOfRange { .. })));
}

/// ~100k edges (160 × 160 squares → 102 400 medial edges).
#[test]
fn fleury_on_100k_edges_completes() {
    let g = Grid { jitter: 0.15, seed: 2, ..Grid::new(160, 160) }.medial();
    assert!(g.edge_count() > 100_000);
    let t0 = std::time::Instant::now();
    let t = run(&g, TourAlgorithm::FleurySmallestTurn);
    let dt = t0.elapsed();
    check_walk(&g, &t, "fleury100k");
    println!("Fleury on {} edges: {:.2} s, avg turn {:.3}°", g.edge_count(), dt.as_secs_f64(), t.metrics.average_turn_deg);
    assert!(dt.as_secs() < 120, "Fleury took {dt:?}");
}

#[test]
fn empty_graph_gives_an_empty_tour() {
    let g = PatternGraph::from_edges(vec![DVec2::ZERO], vec![]).unwrap();
    let t = tour(&g, &TourOptions::default(), &mut Progress::none()).unwrap();
    assert_eq!(t.circuit_count(), 0);
    assert_eq!(t.metrics.jumps, 0);
    assert_eq!(t.metrics.edges, 0);
}

/// The plain rotation-order Hierholzer turns far more than the smallest-turn heuristics.
#[test]
fn baselines_differ() {
    let g = Grid { jitter: 0.15, split: 0.3, seed: 11, ..Grid::new(30, 30) }.medial();
    let v = (0..g.vertex_count() as u32).find(|&v| g.degree(v) == 4 && g.positions[v as usize].distance(DVec2::splat(15.0)) < 1.0).unwrap();
    let o = TourOptions::default().with_start_vertex(v);
    let go = |a| tour(&g, &o.clone().with_algorithm(a), &mut Progress::none()).unwrap();
    let h = go(TourAlgorithm::HierholzerSmallestTurn);
    let f = go(TourAlgorithm::FleurySmallestTurn);
    let p = go(TourAlgorithm::Hierholzer);
    // Observed: on degree-2/4 graphs the two heuristics give the same walk. The stack form of
    // Hierholzer splices each sub-circuit at the latest vertex with unused edges, which is where
    // Fleury's bridge test makes it deviate, with the same smallest-turn choice there.
    assert_eq!(h.steps, f.steps);
    check_walk(&g, &h, "hierholzer-st");
    assert!(p.metrics.average_turn_deg > 2.0 * h.metrics.average_turn_deg);
    println!("H {:.4} F {:.4} P {:.4}", h.metrics.average_turn_deg, f.metrics.average_turn_deg, p.metrics.average_turn_deg);
}
