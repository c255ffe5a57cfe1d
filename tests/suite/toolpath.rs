//! Stage 8 tests: the toolpath of tours over hand-built medial graphs of square grids.

use crate::common::grid_medial;
use decayfab::graph::PatternGraph;
use decayfab::grid::polyline_length;
use decayfab::shape::{ring_length, TargetShape};
use decayfab::toolpath::{toolpath, ExtraPass, SegmentKind, Toolpath, ToolpathOptions, DEFAULT_SPEED_MM_S};
use decayfab::tour::{tour, Tour, TourOptions};
use decayfab::{DVec2, Error, Progress};

fn union(a: &PatternGraph, b: &PatternGraph) -> PatternGraph {
    let n = a.vertex_count() as u32;
    let pos = a.positions.iter().chain(&b.positions).copied().collect();
    let edges = a.edges.iter().copied().chain(b.edges.iter().map(|&[x, y]| [x + n, y + n])).collect();
    PatternGraph::from_edges(pos, edges).unwrap()
}

fn walk(g: &PatternGraph) -> Tour {
    tour(g, &TourOptions::default(), &mut Progress::none()).unwrap()
}

fn build(g: &PatternGraph, t: &Tour, shape: &TargetShape, o: &ToolpathOptions) -> Toolpath {
    let tp = toolpath(g, t, shape, o, &mut Progress::none()).unwrap();
    tp.validate().unwrap();
    tp
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

fn pattern_segments(tp: &Toolpath, layer: usize) -> Vec<&Vec<DVec2>> {
    tp.layers[layer].segments.iter().filter(|s| s.kind == SegmentKind::Pattern).map(|s| &s.points).collect()
}

fn dist_to_polyline(p: DVec2, poly: &[DVec2]) -> f64 {
    poly.windows(2).map(|w| p.distance(decayfab::shape::closest_on_segment(w[0], w[1], p))).fold(f64::INFINITY, f64::min)
}

/// max over points of `a` (every vertex plus samples every `h` mm) of the distance to `b`.
fn directed_hausdorff(a: &[DVec2], b: &[DVec2], h: f64) -> f64 {
    let mut m: f64 = 0.0;
    for w in a.windows(2) {
        let n = (w[0].distance(w[1]) / h).ceil().max(1.0) as usize;
        for k in 0..=n {
            m = m.max(dist_to_polyline(w[0].lerp(w[1], k as f64 / n as f64), b));
        }
    }
    m
}

#[test]
fn polyline_is_the_tour_in_order_and_as_long() {
    let g = grid_medial(4, 1.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::square(4.0).unwrap();
    let start = g.positions[t.vertices[0] as usize];
    let tp = build(&g, &t, &shape, &ToolpathOptions::default().with_layers(1).with_start_near(start));
    assert_eq!(tp.layers.len(), 1);
    assert_eq!(tp.layers[0].segments.len(), 1);
    let expect: Vec<DVec2> = t.closed_vertices(0).iter().map(|&v| g.positions[v as usize]).collect();
    assert_eq!(tp.layers[0].segments[0].points, expect);
    assert!(rel_close(tp.metrics.pattern_length_mm, t.metrics.length_mm, 1e-12));
    assert_eq!(tp.metrics.travel_length_mm, 0.0);
    assert_eq!(tp.metrics.point_count, g.edge_count() + 1);
    // The default start: nearest the bbox min corner (the vertex at (0.5, 0) or (0, 0.5)).
    let d = build(&g, &t, &shape, &ToolpathOptions::default());
    let first = d.layers[0].segments[0].points[0];
    assert!((first.length() - 0.5).abs() < 1e-12, "{first}");
}

#[test]
fn layers_have_their_heights_and_alternate() {
    let g = grid_medial(3, 2.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::square(6.0).unwrap();
    let o = ToolpathOptions::default().with_layers(3).with_layer_height(0.8).with_nozzle_height(0.5).with_alternate_direction(true);
    let tp = build(&g, &t, &shape, &o);
    let z: Vec<f64> = tp.layers.iter().map(|l| l.z_mm).collect();
    assert_eq!(tp.metrics.layers, 3);
    for (got, want) in z.iter().zip([0.5, 1.3, 2.1]) {
        assert!((got - want).abs() < 1e-12, "{z:?}");
    }
    let l0 = pattern_segments(&tp, 0)[0].clone();
    let mut rev = pattern_segments(&tp, 1)[0].clone();
    rev.reverse();
    assert_eq!(l0, rev, "odd layers run backwards");
    assert_eq!(pattern_segments(&tp, 2)[0], &l0);
    assert!(rel_close(tp.metrics.pattern_length_mm, 3.0 * t.metrics.length_mm, 1e-12));
    assert_eq!(tp.metrics.per_layer.len(), 3);
    // Default: two layers, 1 mm apart.
    let d = build(&g, &t, &shape, &ToolpathOptions::default());
    assert_eq!(d.layers.iter().map(|l| l.z_mm).collect::<Vec<_>>(), vec![1.0, 2.0]);
}

#[test]
fn extra_passes_have_the_right_length() {
    let g = grid_medial(3, 1.0, DVec2::ZERO);
    let t = walk(&g);
    let rect = TargetShape::rectangle(DVec2::new(-1.0, -2.0), 7.0, 5.0).unwrap();
    let tp = build(&g, &t, &rect, &ToolpathOptions::default().with_extra_pass(ExtraPass::BoundingBox));
    assert!(rel_close(tp.metrics.pass_length_mm, 2.0 * 2.0 * (7.0 + 5.0), 1e-12), "{}", tp.metrics.pass_length_mm);
    for l in &tp.layers {
        let kinds: Vec<SegmentKind> = l.segments.iter().map(|s| s.kind).collect();
        assert_eq!(kinds.iter().filter(|k| **k == SegmentKind::Pass).count(), 1);
        let last = kinds.iter().rposition(|k| *k == SegmentKind::Pattern).unwrap();
        let first_pass = kinds.iter().position(|k| *k == SegmentKind::Pass).unwrap();
        assert!(first_pass > last, "the pass comes after the pattern: {kinds:?}");
    }
    assert!(tp.metrics.travel_length_mm > 0.0, "pattern and pass are joined by travel");

    let outer = vec![DVec2::new(-1.0, -1.0), DVec2::new(5.0, -1.0), DVec2::new(5.0, 5.0), DVec2::new(-1.0, 5.0)];
    let hole = vec![DVec2::new(1.2, 1.2), DVec2::new(1.8, 1.2), DVec2::new(1.8, 1.8), DVec2::new(1.2, 1.8)];
    let holed = TargetShape::new(&outer, &[hole]).unwrap();
    let with = build(&g, &t, &holed, &ToolpathOptions::default().with_layers(1).with_extra_pass(ExtraPass::Perimeter { holes: true }));
    assert!(rel_close(with.metrics.pass_length_mm, holed.perimeter(), 1e-12));
    assert_eq!(with.layers[0].segments.iter().filter(|s| s.kind == SegmentKind::Pass).count(), 2);
    let without = build(&g, &t, &holed, &ToolpathOptions::default().with_layers(1).with_extra_pass(ExtraPass::Perimeter { holes: false }));
    assert!(rel_close(without.metrics.pass_length_mm, ring_length(holed.outer()), 1e-12));
    assert!(rel_close(without.metrics.pass_length_mm, 24.0, 1e-12));
}

#[test]
fn start_is_the_tour_vertex_nearest_the_requested_point() {
    let g = grid_medial(5, 1.0, DVec2::new(10.0, 20.0));
    let t = walk(&g);
    let shape = TargetShape::rectangle(DVec2::new(10.0, 20.0), 5.0, 5.0).unwrap();
    for p in [DVec2::new(14.9, 20.1), DVec2::new(12.2, 23.7), DVec2::new(0.0, 100.0)] {
        let tp = build(&g, &t, &shape, &ToolpathOptions::default().with_start_near(p));
        let first = tp.layers[0].segments[0].points[0];
        let best = t.vertices.iter().map(|&v| g.positions[v as usize].distance(p)).fold(f64::INFINITY, f64::min);
        assert_eq!(first.distance(p), best, "start {first} for {p}");
        let seg = &tp.layers[0].segments[0].points;
        assert_eq!(seg.first(), seg.last(), "the rotated circuit stays closed");
        assert!(rel_close(polyline_length(seg), t.metrics.length_mm, 1e-12));
    }
}

#[test]
fn smoothing_stays_within_tolerance_and_lowers_the_turn() {
    let g = grid_medial(3, 1.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::rectangle(DVec2::new(-0.5, -0.5), 4.0, 4.0).unwrap();
    let base = ToolpathOptions::default().with_layers(1).with_extra_pass(ExtraPass::BoundingBox);
    let raw = build(&g, &t, &shape, &base);
    for tol in [0.01, 0.05, 0.3] {
        let sm = build(&g, &t, &shape, &base.clone().with_smoothing(tol));
        assert!(sm.metrics.smoothed_corners > 0);
        assert!(sm.metrics.max_smoothing_deviation_mm <= tol * (1.0 + 1e-12));
        assert!(sm.metrics.max_turn_deg < sm.metrics.input_max_turn_deg, "{:?}", sm.metrics);
        assert!(sm.metrics.max_turn_deg <= 0.5 * raw.metrics.max_turn_deg + 1e-9);
        assert_eq!(raw.metrics.input_max_turn_deg, raw.metrics.max_turn_deg);
        for kind in [SegmentKind::Pattern, SegmentKind::Pass] {
            let a: Vec<&Vec<DVec2>> = raw.layers[0].segments.iter().filter(|s| s.kind == kind).map(|s| &s.points).collect();
            let b: Vec<&Vec<DVec2>> = sm.layers[0].segments.iter().filter(|s| s.kind == kind).map(|s| &s.points).collect();
            assert_eq!(a.len(), b.len());
            for (a, b) in a.iter().zip(&b) {
                let h = directed_hausdorff(a, b, tol / 20.0).max(directed_hausdorff(b, a, tol / 20.0));
                assert!(h <= tol, "{kind:?} tol {tol}: Hausdorff {h}");
                assert!(h >= 0.3 * tol, "{kind:?} tol {tol}: Hausdorff {h} — smoothing barely acted");
                assert!(polyline_length(b) < polyline_length(a), "fillets cut corners");
            }
        }
    }
}

#[test]
fn resampling_bounds_segments_and_keeps_length() {
    let g = grid_medial(3, 1.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::square(3.0).unwrap();
    let base = ToolpathOptions::default().with_extra_pass(ExtraPass::BoundingBox).with_smoothing(0.05);
    let plain = build(&g, &t, &shape, &base);
    for o in [base.clone().with_max_segment(0.1), base.clone().with_step(0.13), base.clone().with_step(0.3).with_max_segment(0.07)] {
        let limit = o.step_mm.into_iter().chain(o.max_segment_mm).fold(f64::INFINITY, f64::min);
        let tp = build(&g, &t, &shape, &o);
        for s in tp.layers.iter().flat_map(|l| &l.segments).filter(|s| s.kind.is_extrusion()) {
            for w in s.points.windows(2) {
                let d = w[0].distance(w[1]);
                assert!(d <= limit * (1.0 + 1e-12) && d > 0.0, "segment {d} over {limit}");
            }
        }
        assert!(tp.metrics.max_segment_length_mm <= limit * (1.0 + 1e-12));
        assert!(tp.metrics.point_count > plain.metrics.point_count);
        assert!(rel_close(tp.metrics.pattern_length_mm, plain.metrics.pattern_length_mm, 1e-9));
        assert!(rel_close(tp.metrics.pass_length_mm, plain.metrics.pass_length_mm, 1e-9));
        // Every original point is still there.
        let pts = &tp.layers[0].segments[0].points;
        for p in &plain.layers[0].segments[0].points {
            assert!(pts.contains(p));
        }
    }
}

#[test]
fn print_time_is_length_over_speed() {
    let g = union(&grid_medial(2, 1.0, DVec2::ZERO), &grid_medial(2, 1.0, DVec2::new(5.0, 0.0)));
    let t = walk(&g);
    let shape = TargetShape::rectangle(DVec2::new(-1.0, -1.0), 9.0, 4.0).unwrap();
    let o = ToolpathOptions::default().with_extra_pass(ExtraPass::BoundingBox).with_speed(20.0).with_travel_speed(100.0);
    let tp = build(&g, &t, &shape, &o);
    let m = &tp.metrics;
    assert!(m.travel_length_mm > 0.0);
    assert!(rel_close(m.print_time_s, m.total_extruded_mm / 20.0 + m.travel_length_mm / 100.0, 1e-12));
    assert!(rel_close(m.total_extruded_mm, m.pattern_length_mm + m.pass_length_mm, 1e-12));
    let per: f64 = m.per_layer.iter().map(|l| l.print_time_s).sum();
    assert!(rel_close(per, m.print_time_s, 1e-12));
    for l in &m.per_layer {
        assert!(rel_close(l.print_time_s, l.extruded_mm / 20.0 + l.travel_length_mm / 100.0, 1e-12));
    }
    let d = build(&g, &t, &shape, &ToolpathOptions::default());
    assert!((DEFAULT_SPEED_MM_S - 83.333_333_333).abs() < 1e-6);
    assert!(rel_close(
        d.metrics.print_time_s,
        d.metrics.total_extruded_mm / DEFAULT_SPEED_MM_S + d.metrics.travel_length_mm / DEFAULT_SPEED_MM_S,
        1e-12
    ));
    assert_eq!(d.options.pressure_psi, 40.0);
}

#[test]
fn two_components_are_joined_by_travel() {
    let g = union(&grid_medial(2, 1.0, DVec2::ZERO), &grid_medial(3, 1.0, DVec2::new(6.0, 1.0)));
    let t = walk(&g);
    assert_eq!(t.circuit_count(), 2);
    let shape = TargetShape::rectangle(DVec2::ZERO, 9.0, 4.0).unwrap();
    let tp = build(&g, &t, &shape, &ToolpathOptions::default().with_layers(1));
    let kinds: Vec<SegmentKind> = tp.layers[0].segments.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, vec![SegmentKind::Pattern, SegmentKind::Travel, SegmentKind::Pattern]);
    let s = &tp.layers[0].segments;
    assert_eq!(s[1].points, vec![*s[0].points.last().unwrap(), s[2].points[0]]);
    assert!(s[1].points[0].x < 2.5 && s[1].points[1].x > 5.5, "the travel crosses the gap");
    assert_eq!(tp.metrics.travel_segment_count, 1);
    assert!(rel_close(tp.metrics.pattern_length_mm, t.metrics.length_mm, 1e-12));
}

#[test]
fn bad_options_and_tours_are_errors() {
    let g = grid_medial(2, 1.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::square(2.0).unwrap();
    let d = ToolpathOptions::default();
    let cases: Vec<(ToolpathOptions, &str)> = vec![
        (d.clone().with_layers(0), "layers"),
        (d.clone().with_layer_height(-1.0), "layer_height_mm"),
        (d.clone().with_layer_height(0.0), "layer_height_mm"),
        (d.clone().with_nozzle_height(f64::NAN), "nozzle_height_mm"),
        (d.clone().with_smoothing(-0.1), "smoothing_tolerance_mm"),
        (d.clone().with_smoothing(f64::NAN), "smoothing_tolerance_mm"),
        (d.clone().with_step(0.0), "step_mm"),
        (d.clone().with_max_segment(-2.0), "max_segment_mm"),
        (d.clone().with_max_segment(1e-12), "estimated toolpath points"),
        (d.clone().with_speed(f64::NAN), "speed_mm_s"),
        (d.clone().with_travel_speed(0.0), "travel_speed_mm_s"),
        (d.clone().with_pressure(-40.0), "pressure_psi"),
        (d.clone().with_start_near(DVec2::new(f64::INFINITY, 0.0)), "start_near_mm"),
    ];
    for (o, field) in cases {
        let e = toolpath(&g, &t, &shape, &o, &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
    let empty = PatternGraph::from_edges(vec![DVec2::ZERO], vec![]).unwrap();
    let et = walk(&empty);
    assert!(matches!(toolpath(&empty, &et, &shape, &d, &mut Progress::none()), Err(Error::InvalidArgument { .. })));
    let other = grid_medial(3, 1.0, DVec2::ZERO);
    let wrong = walk(&other);
    assert!(toolpath(&g, &wrong, &shape, &d, &mut Progress::none()).unwrap_err().to_string().contains("tour"));
    let mut stop = |_f: f64| false;
    assert_eq!(toolpath(&g, &t, &shape, &d, &mut Progress::new(&mut stop)), Err(Error::Cancelled));
    // The graph's fields are public: an edge of the tour moved to a vertex that does not exist,
    // or a position made NaN, is an error naming the graph (it used to index out of bounds).
    let used = t.steps[0].edge as usize;
    let mut foreign = g.clone();
    foreign.edges[used][1] = 999;
    let e = toolpath(&foreign, &t, &shape, &d, &mut Progress::none()).unwrap_err();
    assert!(matches!(&e, Error::InvalidArgument { argument, .. } if argument == "graph"), "{e}");
    let mut nan = g.clone();
    nan.positions[t.vertices[3] as usize].y = f64::NAN;
    let e = toolpath(&nan, &t, &shape, &d, &mut Progress::none()).unwrap_err();
    assert!(matches!(&e, Error::InvalidArgument { argument, .. } if argument == "graph"), "{e}");
}

#[test]
fn same_input_same_toolpath_and_validate_catches_breaks() {
    let g = union(&grid_medial(3, 1.0, DVec2::ZERO), &grid_medial(2, 0.5, DVec2::new(4.0, 4.0)));
    let t = walk(&g);
    let shape = TargetShape::rectangle(DVec2::ZERO, 6.0, 6.0).unwrap();
    let o = ToolpathOptions::default()
        .with_extra_pass(ExtraPass::Perimeter { holes: false })
        .with_smoothing(0.05)
        .with_step(0.2)
        .with_alternate_direction(true);
    let a = build(&g, &t, &shape, &o);
    let b = build(&g, &t, &shape, &o);
    assert_eq!(a, b);
    let mut broken = a.clone();
    broken.layers[1].segments[0].points[0].x += 1e-3;
    assert!(broken.validate().is_err());
    let mut swapped = a.clone();
    swapped.layers.swap(0, 1);
    assert!(swapped.validate().is_err());
    let mut lied = a.clone();
    lied.metrics.print_time_s *= 1.01;
    assert!(lied.validate().is_err());
    // Every metric the layers determine is compared, and the options are checked.
    let mut lied = a.clone();
    lied.metrics.max_turn_deg += 1.0;
    assert!(lied.validate().is_err());
    let mut lied = a.clone();
    lied.metrics.per_layer[0].points += 1;
    assert!(lied.validate().is_err());
    let mut bad_speed = a;
    bad_speed.options.speed_mm_s = 0.0;
    assert!(bad_speed.validate().unwrap_err().to_string().contains("toolpath.options.speed_mm_s"));
}

#[test]
fn point_arrays_are_the_csv_rows() {
    let g = grid_medial(3, 2.0, DVec2::ZERO);
    let t = walk(&g);
    let shape = TargetShape::square(6.0).unwrap();
    let tp = build(&g, &t, &shape, &ToolpathOptions::default().with_layers(2).with_extra_pass(ExtraPass::BoundingBox));
    let a = tp.point_arrays();
    let n = tp.point_count();
    assert_eq!((a.xyz.len(), a.layer.len(), a.segment.len(), a.kind.len()), (3 * n, n, n, n));
    let csv = decayfab::export::to_csv(&tp);
    for (i, row) in csv.lines().skip(1).enumerate() {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f[0].parse::<u32>().unwrap(), a.layer[i]);
        assert_eq!(f[1].parse::<u32>().unwrap(), a.segment[i]);
        assert_eq!(f[2], a.kind[i].name());
        for k in 0..3 {
            assert!((f[3 + k].parse::<f64>().unwrap() - a.xyz[3 * i + k]).abs() <= 1e-6, "row {i}");
        }
    }
    assert_eq!(csv.lines().count(), n + 1);
}
