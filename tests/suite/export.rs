//! Export tests: SVG, CSV, JSON and G-code of toolpaths over hand-built medial graphs.

use crate::common::grid_medial;
use decayfab::export::{
    csv::CSV_HEADER, to_csv, to_gcode, to_json, toolpath_svg, write_csv, write_gcode, write_json, write_toolpath_svg, GcodeOptions,
    JsonValue, SvgOptions,
};
use decayfab::graph::PatternGraph;
use decayfab::shape::TargetShape;
use decayfab::toolpath::{toolpath, ExtraPass, SegmentKind, Toolpath, ToolpathOptions};
use decayfab::tour::{tour, Tour, TourOptions};
use decayfab::{DVec2, Error, Progress};

/// Two components (so there is travel), a bbox pass, two layers, smoothing and resampling.
fn sample() -> (Toolpath, Tour) {
    sample_with(|o| o)
}

/// [`sample`] with its toolpath options changed by `change`.
fn sample_with(change: impl Fn(ToolpathOptions) -> ToolpathOptions) -> (Toolpath, Tour) {
    let a = grid_medial(3, 1.0, DVec2::ZERO);
    let b = grid_medial(2, 1.0, DVec2::new(5.0, 1.0));
    let n = a.vertex_count() as u32;
    let pos = a.positions.iter().chain(&b.positions).copied().collect();
    let edges = a.edges.iter().copied().chain(b.edges.iter().map(|&[x, y]| [x + n, y + n])).collect();
    let g = PatternGraph::from_edges(pos, edges).unwrap();
    let t = tour(&g, &TourOptions::default(), &mut Progress::none()).unwrap();
    let shape = TargetShape::rectangle(DVec2::new(-0.5, -0.5), 8.0, 4.0).unwrap();
    let o = change(ToolpathOptions::default().with_extra_pass(ExtraPass::BoundingBox).with_smoothing(0.05).with_max_segment(0.5));
    let tp = toolpath(&g, &t, &shape, &o, &mut Progress::none()).unwrap();
    tp.validate().unwrap();
    (tp, t)
}

/// Tag names in document order as (name, kind): kind 'o' open, 'c' close, 's' self-closing.
fn tags(doc: &str) -> Vec<(String, char, String)> {
    let mut out = Vec::new();
    let mut rest = doc;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unterminated tag") + i;
        let body = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if body.starts_with('?') {
            continue;
        }
        let (kind, inner) = if let Some(b) = body.strip_prefix('/') {
            ('c', b)
        } else if let Some(b) = body.strip_suffix('/') {
            ('s', b)
        } else {
            ('o', body)
        };
        let name = inner.split_whitespace().next().unwrap_or("").to_string();
        let id = inner.split("id=\"").nth(1).map(|s| s.split('"').next().unwrap().to_string()).unwrap_or_default();
        out.push((name, kind, id));
    }
    out
}

#[test]
fn svg_is_well_formed_with_one_polyline_per_segment() {
    let (tp, _) = sample();
    let shape = TargetShape::rectangle(DVec2::new(-0.5, -0.5), 8.0, 4.0).unwrap();
    let doc = toolpath_svg(&tp, Some(&shape), &SvgOptions::default().with_arrows(2.0)).unwrap();
    assert_eq!(doc, toolpath_svg(&tp, Some(&shape), &SvgOptions::default().with_arrows(2.0)).unwrap());
    let mut stack: Vec<(String, String)> = Vec::new();
    let mut per_layer = vec![0usize; tp.layers.len()];
    let mut arrows = 0;
    for (name, kind, id) in tags(&doc) {
        match kind {
            'o' => stack.push((name, id)),
            'c' => assert_eq!(stack.pop().map(|s| s.0), Some(name.clone()), "unbalanced </{name}>"),
            _ => {
                let layer = stack.iter().find_map(|(_, id)| id.strip_prefix("layer-").and_then(|s| s.parse::<usize>().ok()));
                if name == "polyline" {
                    per_layer[layer.expect("polyline outside a layer")] += 1;
                }
                if name == "polygon" && layer.is_some() {
                    arrows += 1;
                }
            }
        }
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
    for (l, n) in tp.layers.iter().zip(&per_layer) {
        assert_eq!(l.segments.len(), *n);
    }
    assert!(arrows > 10, "{arrows} arrows");
    assert_eq!(doc.matches("stroke-dasharray").count(), tp.layers.len(), "travel dashed in every layer");
    assert!(doc.contains("<g id=\"layer-1-pass\"") && doc.contains("<g id=\"start\""));
    assert!(doc.contains("#1f77b4") && doc.contains("#d62728"), "layers in distinct colours");
    let no_travel = toolpath_svg(&tp, None, &SvgOptions::default().with_travel(false).with_start_marker(false)).unwrap();
    assert_eq!(no_travel.matches("<polyline").count(), tp.metrics.extrusion_segment_count);
    assert!(!no_travel.contains("start"));
    assert!(toolpath_svg(&tp, None, &SvgOptions::default().with_stroke_width(0.0)).is_err());
}

#[test]
fn csv_has_one_parseable_row_per_point() {
    let (tp, _) = sample();
    let csv = to_csv(&tp);
    assert_eq!(csv, to_csv(&tp));
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), tp.point_count());
    let mut prev_cum = 0.0;
    let mut i = 0;
    let mut seg_index = 0;
    for (li, l) in tp.layers.iter().enumerate() {
        for s in &l.segments {
            for p in &s.points {
                let f: Vec<&str> = rows[i].split(',').collect();
                assert_eq!(f.len(), 8, "{}", rows[i]);
                assert_eq!(f[0].parse::<usize>().unwrap(), li);
                assert_eq!(f[1].parse::<usize>().unwrap(), seg_index);
                assert_eq!(f[2], s.kind.name());
                let x: f64 = f[3].parse().unwrap();
                let y: f64 = f[4].parse().unwrap();
                let z: f64 = f[5].parse().unwrap();
                assert!((x - p.x).abs() <= 5e-7 && (y - p.y).abs() <= 5e-7 && (z - l.z_mm).abs() <= 5e-7);
                assert_eq!(f[6], if s.kind.is_extrusion() { "1" } else { "0" });
                let cum: f64 = f[7].parse().unwrap();
                assert!(cum >= prev_cum);
                prev_cum = cum;
                i += 1;
            }
            seg_index += 1;
        }
    }
    let total = tp.metrics.total_extruded_mm + tp.metrics.travel_length_mm;
    assert!((prev_cum - total).abs() < 1e-5, "{prev_cum} vs {total}");
}

#[test]
fn json_parses_and_holds_every_metric() {
    let (tp, t) = sample();
    let extra = [
        ("source", JsonValue::from("unit test")),
        ("seed", JsonValue::from(7usize)),
        ("fidelity", JsonValue::object([("l1", JsonValue::from(0.125))])),
    ];
    let text = to_json(&tp, Some(&t.metrics), &extra).unwrap();
    assert_eq!(text, to_json(&tp, Some(&t.metrics), &extra).unwrap());
    let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    let m = &v["toolpath"];
    let keys = [
        "layers",
        "pattern_length_mm",
        "pass_length_mm",
        "travel_length_mm",
        "total_extruded_mm",
        "extrusion_time_s",
        "travel_time_s",
        "print_time_s",
        "segment_count",
        "extrusion_segment_count",
        "travel_segment_count",
        "point_count",
        "input_max_turn_deg",
        "max_turn_deg",
        "smoothed_corners",
        "max_smoothing_deviation_mm",
        "max_segment_length_mm",
        "per_layer",
    ];
    for k in keys {
        assert!(m.get(k).is_some(), "missing toolpath.{k}");
    }
    assert_eq!(m.as_object().unwrap().len(), keys.len());
    assert_eq!(m["print_time_s"].as_f64().unwrap(), tp.metrics.print_time_s, "round-trip float");
    assert_eq!(m["point_count"].as_u64().unwrap() as usize, tp.metrics.point_count);
    assert_eq!(m["per_layer"].as_array().unwrap().len(), 2);
    for k in ["z_mm", "pattern_length_mm", "pass_length_mm", "travel_length_mm", "extruded_mm", "print_time_s", "segments", "points"] {
        assert!(m["per_layer"][1].get(k).is_some(), "missing per_layer.{k}");
    }
    for k in [
        "average_turn_deg",
        "max_turn_deg",
        "total_turn_deg",
        "lower_bound_deg",
        "lower_bound_total_deg",
        "gap_deg",
        "self_crossings",
        "jumps",
        "components",
        "length_mm",
        "jump_length_mm",
        "edges",
        "transitions",
    ] {
        assert!(v["tour"].get(k).is_some(), "missing tour.{k}");
    }
    assert_eq!(v["tour"]["jumps"].as_u64(), Some(1));
    assert_eq!(v["options"]["speed_mm_s"].as_f64(), Some(tp.options.speed_mm_s));
    assert_eq!(v["options"]["extra_pass"].as_str(), Some("bounding_box"));
    assert_eq!(v["options"]["step_mm"], serde_json::Value::Null);
    assert_eq!(v["source"].as_str(), Some("unit test"));
    assert_eq!(v["fidelity"]["l1"].as_f64(), Some(0.125));
    assert!(to_json(&tp, None, &[]).unwrap().find("\"tour\"").is_none());
    assert!(to_json(&tp, None, &[("tour", JsonValue::Null)]).is_err());
    assert!(to_json(&tp, None, &[("a", JsonValue::Null), ("a", JsonValue::Null)]).is_err());
}

#[test]
fn gcode_has_one_g1_per_point_and_brackets_extrusion() {
    let (tp, _) = sample();
    for (on, off) in [("M106", "M107"), ("M3", "M5")] {
        let o = GcodeOptions::default().with_commands(on, off);
        let g = to_gcode(&tp, &o).unwrap();
        assert_eq!(g, to_gcode(&tp, &o).unwrap());
        assert!(g.contains("\nG21\nG90\n"));
        assert!(g.starts_with("; decayfab") && g.contains("; print_time_s: "));
        let lines: Vec<&str> = g.lines().collect();
        assert_eq!(lines.iter().filter(|l| l.starts_with("G1 ")).count(), tp.point_count());
        assert_eq!(lines.iter().filter(|l| **l == on).count(), tp.metrics.extrusion_segment_count);
        assert_eq!(lines.iter().filter(|l| **l == off).count(), tp.metrics.extrusion_segment_count + 1);
        let print_feed = format!("F{:.1}", tp.options.speed_mm_s * 60.0);
        assert_eq!(print_feed, "F5000.0");
        // Walk the program: while extruding every G1 is at the print feed and the G1 count per
        // on/off bracket is the segment's point count minus its first point.
        let mut on_state = false;
        let mut in_bracket = 0usize;
        let mut brackets = Vec::new();
        for l in &lines {
            if *l == on {
                assert!(!on_state, "on twice");
                on_state = true;
                in_bracket = 0;
            } else if *l == off {
                if on_state {
                    brackets.push(in_bracket);
                }
                on_state = false;
            } else if l.starts_with("G1 ") {
                let feed = l.rsplit(' ').next().unwrap();
                if on_state {
                    assert_eq!(feed, print_feed, "{l}");
                    in_bracket += 1;
                } else {
                    assert_eq!(feed, "F5000.0", "travel feed = default travel speed·60");
                }
                let z: f64 = l.split(' ').find(|w| w.starts_with('Z')).unwrap()[1..].parse().unwrap();
                assert!(z == 1.0 || z == 2.0);
            }
        }
        let expect: Vec<usize> =
            tp.layers.iter().flat_map(|l| &l.segments).filter(|s| s.kind.is_extrusion()).map(|s| s.points.len() - 1).collect();
        assert_eq!(brackets, expect);
    }
    let tp2 = sample_with(|o| o.with_travel_speed(200.0)).0;
    let g2 = to_gcode(&tp2, &GcodeOptions::default().with_decimals(2).with_header(false)).unwrap();
    assert!(g2.contains(" F12000.0") && g2.starts_with("G21"));
    assert!(g2.lines().filter(|l| l.starts_with("G1 X")).all(|l| l.split(' ').nth(1).unwrap().split('.').nth(1).unwrap().len() == 2));
    assert!(to_gcode(&tp, &GcodeOptions::default().with_commands("", "M5")).is_err());
    assert!(to_gcode(&tp, &GcodeOptions::default().with_commands("M3\nG28", "M5")).is_err());
    assert!(to_gcode(&tp, &GcodeOptions::default().with_decimals(12)).is_err());
    assert!(tp.layers.iter().flat_map(|l| &l.segments).any(|s| s.kind == SegmentKind::Travel));
}

#[test]
fn writers_write_files_and_name_the_path_on_failure() {
    let (tp, t) = sample();
    let dir = std::env::temp_dir().join(format!("decayfab-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_csv(dir.join("a.csv"), &tp).unwrap();
    write_json(dir.join("a.json"), &tp, Some(&t.metrics), &[]).unwrap();
    write_gcode(dir.join("a.gcode"), &tp, &GcodeOptions::default()).unwrap();
    write_toolpath_svg(dir.join("a.svg"), &tp, None, &SvgOptions::default()).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), to_csv(&tp));
    assert_eq!(std::fs::read_to_string(dir.join("a.gcode")).unwrap(), to_gcode(&tp, &GcodeOptions::default()).unwrap());
    let bad = dir.join("missing").join("x.csv");
    match write_csv(&bad, &tp) {
        Err(Error::Io { path, .. }) => assert!(path.contains("missing")),
        other => panic!("{other:?}"),
    }
    assert!(matches!(write_json(dir.join("missing/x.json"), &tp, None, &[]), Err(Error::Io { .. })));
    assert!(matches!(write_gcode(dir.join("missing/x.gcode"), &tp, &GcodeOptions::default()), Err(Error::Io { .. })));
    assert!(matches!(write_toolpath_svg(dir.join("missing/x.svg"), &tp, None, &SvgOptions::default()), Err(Error::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The fields of a toolpath are public: the exports validate it first, so a non-finite point,
/// an empty first segment, a speed that is not positive or metrics that do not describe the
/// layers are errors naming the toolpath, never a panic, a hang or `NaN` in G-code.
#[test]
fn exports_refuse_a_hand_broken_toolpath() {
    let (tp, t) = sample();
    let mut nan = tp.clone();
    nan.layers[0].segments.iter_mut().find(|s| s.points.len() > 2).unwrap().points[2].x = f64::NAN;
    let mut inf = tp.clone();
    inf.layers[0].segments[0].points[1].y = f64::INFINITY;
    let mut empty = tp.clone();
    empty.layers[0].segments[0].points.clear();
    let mut fast = tp.clone();
    fast.options.speed_mm_s = -83.0;
    let mut lied = tp.clone();
    lied.metrics.pattern_length_mm *= 2.0;
    let mut lied_layer = tp.clone();
    lied_layer.metrics.per_layer[1].travel_length_mm += 1.0;
    let dir = std::env::temp_dir().join(format!("decayfab-export-broken-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, bad) in
        [("nan", &nan), ("inf", &inf), ("empty", &empty), ("speed", &fast), ("metrics", &lied), ("layer metrics", &lied_layer)]
    {
        let named = |r: Result<String, Error>| {
            let e = r.expect_err(name).to_string();
            assert!(e.contains("toolpath"), "{name}: {e}");
        };
        named(to_gcode(bad, &GcodeOptions::default()));
        named(toolpath_svg(bad, None, &SvgOptions::default()));
        named(to_json(bad, Some(&t.metrics), &[]));
        let path = dir.join("broken.csv");
        let e = write_csv(&path, bad).expect_err(name).to_string();
        assert!(e.contains("toolpath"), "{name}: {e}");
        assert!(!path.exists(), "{name}: nothing is written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(to_gcode(&tp, &GcodeOptions::default()).is_ok());
}
