//! The one-shot pipeline on the paper's four Euler-path samples (Results §3.1, Fig. 3c).

use decayfab::field::ConstantField;
use decayfab::pipeline::{run_pipeline, PatternKind, PipelineOptions, PipelineResult};
use decayfab::samples::PaperSample;
use decayfab::toolpath::{ExtraPass, ToolpathOptions};
use decayfab::{Error, Progress};

fn run(sample: PaperSample) -> PipelineResult {
    let options = PipelineOptions::default()
        .with_pattern_length(sample.pattern_length_mm())
        .with_toolpath(ToolpathOptions::default().with_extra_pass(ExtraPass::BoundingBox));
    run_pipeline(&sample.shape(), &sample.material(), &ConstantField::new(0.0).unwrap(), &options, &mut Progress::none()).unwrap()
}

#[test]
fn paper_samples_hit_the_paper_lengths_and_are_one_stroke() {
    for sample in PaperSample::ALL {
        let r = run(sample);
        let m = &r.metrics;
        let tp = &r.toolpath.metrics;
        // One layer of pattern plus its bounding-box pass, against the paper's printed length.
        let per_layer = (tp.pattern_length_mm + tp.pass_length_mm) / tp.layers as f64;
        let miss = (per_layer - sample.paper_length_mm()) / sample.paper_length_mm();
        eprintln!(
            "{}: {} points, {} triangles, merged {:.1} %, pattern {:.0} mm + pass {:.0} mm = {:.0} mm vs paper {:.0} ({:+.2} %), \
             avg turn {:.2}°, LB {:.2}°, jumps {}, fidelity@10mm L1 {:.3} r {:.3}, alignment error {:.2}°, runs {}",
            sample.name(),
            m.points,
            m.triangles,
            100.0 * m.quads.merged_share,
            m.pattern_length_mm,
            tp.pass_length_mm / tp.layers as f64,
            per_layer,
            sample.paper_length_mm(),
            100.0 * miss,
            r.tour.metrics.average_turn_deg,
            r.tour.metrics.lower_bound_deg,
            r.tour.metrics.jumps,
            m.fidelity[1].relative_l1,
            m.fidelity[1].pearson_r,
            m.alignment_error_deg,
            m.budget_runs
        );
        assert!(miss.abs() <= 0.03, "{}: {per_layer:.0} mm vs {} mm", sample.name(), sample.paper_length_mm());
        // One continuous stroke: an Eulerian graph of degrees 2 and 4, every edge once, no jumps.
        assert!(m.degree_histogram.iter().enumerate().all(|(d, &n)| n == 0 || d == 2 || d == 4), "{:?}", m.degree_histogram);
        assert!(r.graph.is_eulerian());
        assert_eq!(r.tour.metrics.jumps, 0);
        let mut used = vec![0u32; r.graph.edge_count()];
        for s in &r.tour.steps {
            used[s.edge as usize] += 1;
        }
        assert!(used.iter().all(|&u| u == 1), "{}: every edge exactly once", sample.name());
        r.quad_mesh.validate().unwrap();
        r.toolpath.validate().unwrap();
    }
}

#[test]
fn same_input_same_output() {
    let a = run(PaperSample::Gyroid);
    let b = run(PaperSample::Gyroid);
    assert_eq!(a.stipple.points, b.stipple.points);
    assert_eq!(a.tour.steps, b.tour.steps);
    assert_eq!(a.toolpath.layers, b.toolpath.layers);
}

#[test]
fn bad_options_and_cancellation_are_errors() {
    let s = PaperSample::PointSource;
    let field = ConstantField::new(0.0).unwrap();
    let go = |o: PipelineOptions| run_pipeline(&s.shape(), &s.material(), &field, &o, &mut Progress::none()).map(|_| ());
    assert!(go(PipelineOptions::default().with_pattern_length(-1.0)).unwrap_err().to_string().contains("pattern_length_mm"));
    assert!(go(PipelineOptions::default().with_pattern_length(f64::NAN)).unwrap_err().to_string().contains("pattern_length_mm"));
    assert!(go(PipelineOptions::default().with_toolpath(ToolpathOptions::default().with_layers(0))).is_err());
    assert!(go(PipelineOptions { budget_tolerance: f64::NAN, ..PipelineOptions::default() }).is_err());
    let mut calls = 0;
    let mut cancel = |_f: f64| {
        calls += 1;
        calls < 3
    };
    let r = run_pipeline(&s.shape(), &s.material(), &field, &PipelineOptions::default(), &mut Progress::new(&mut cancel));
    assert_eq!(r.unwrap_err(), Error::Cancelled);
}

/// Runs the default pipeline with `pattern`, once with greedy and once with matching pairing, on
/// a uniform 4 mm pattern over a 150 mm square with a constant field at `angle_deg`; returns
/// (merged share, length-weighted δ of the toolpath against the field, degrees) per method.
fn uniform_square(angle_deg: f64, pattern: PatternKind) -> Vec<(f64, f64)> {
    use decayfab::mapping::{ConstantSource, MaterialDensity, StrandFamilies};
    use decayfab::quadrangulation::QuadMethod;
    use std::sync::Arc;
    let shape = decayfab::shape::TargetShape::square(150.0).unwrap();
    let material = MaterialDensity::new(Arc::new(ConstantSource::new(1.0).unwrap()), 4.0, 4.0, StrandFamilies::Two).unwrap();
    let field = ConstantField::new(angle_deg).unwrap();
    [QuadMethod::Greedy, QuadMethod::Matching]
        .into_iter()
        .map(|method| {
            let base = PipelineOptions::default().with_pattern(pattern);
            let quad = base.quad.with_method(method);
            let r = run_pipeline(&shape, &material, &field, &base.with_quad(quad), &mut Progress::none()).unwrap();
            eprintln!(
                "{pattern:?}, field {angle_deg}°, {method:?}: {} points, merged {:.2} %, leftover {}, η mean {:.3}, alignment error {:.2}°, \
                 avg turn {:.2}°",
                r.metrics.points,
                100.0 * r.metrics.quads.merged_share,
                r.metrics.quads.leftover_triangles,
                r.metrics.quads.quality_mean,
                r.metrics.alignment_error_deg,
                r.tour.metrics.average_turn_deg
            );
            (r.metrics.quads.merged_share, r.metrics.alignment_error_deg)
        })
        .collect()
}

/// Acceptance on the uniform square: "constant field on a 150 mm square with uniform density: ≥ 95 % of
/// triangles merged greedily and ≥ 98 % with matching; length-weighted mean deviation of
/// toolpath segments from the field ≤ 8°" — asserted for both methods, with the pipeline's
/// default options otherwise (lattice alignment, quads of η ≥ 0.6).
///
/// Which configuration: the merged share is a property of the quad mesh, and the mesh follows
/// the field rotated by 45° in the medial pattern (its strands run along the quad diagonals)
/// and the field itself in the dual pattern. "A constant field on a square" is the case where
/// that lattice is parallel to the square's sides:
/// - medial pattern (the default) with the field at 45° (strands at ±45°);
/// - dual pattern with the field at 0° (strands along the sides).
///
/// At other angles every lattice row that reaches a side ends in a leftover triangle (one per
/// h / sin α of boundary, α the angle between lattice and side), which no convex pairing can
/// absorb without bending the lattice: see [`uniform_square_other_angles`] (medial 30°, α = 15°:
/// exactly 98.0 %; dual 30°: 96.3 %) and
/// [`medial_pattern_at_zero_degrees_meets_its_half_diamond_bound`] (α = 45°: ≤ 94.9 %).
///
/// Measured 2026-12-13 (greedy / matching: merged, δ): medial 45°: 99.45 / 99.45 %,
/// 1.32 / 1.32°; dual 0°: 99.37 / 99.37 %, 0.52 / 0.52° (the η floor leaves the matching no
/// pairs greedy pairing missed). Before the lattice alignment: medial 45° greedy 92.6 %, 7.81°,
/// matching 99.2 %, 11.46°.
#[test]
fn uniform_square_acceptance() {
    for (pattern, angle) in [(PatternKind::Medial, 45.0), (PatternKind::Dual, 0.0)] {
        let r = uniform_square(angle, pattern);
        assert!(r[0].0 >= 0.95 && r[1].0 >= 0.98, "{pattern:?} {angle}°: {r:?}");
        assert!(r[1].0 >= r[0].0, "{pattern:?} {angle}°: matching pairs at least as many as greedy: {r:?}");
        assert!(r[0].1 <= 8.0 && r[1].1 <= 8.0, "{pattern:?} {angle}°: {r:?}");
    }
}

/// Medial pattern, field at 0°: the quads are diamonds (45° to every side). Each side then cuts
/// the lattice through its nodes, every h√2, leaving one half-diamond triangle per h√2 of
/// boundary, and no pairing of a half-diamond is convex without bending the lattice (its only
/// neighbours are the two diamonds beside it, and either union has a 180° corner). With
/// h = √2 · 4 mm, a perfect lattice has 2·A/h² interior triangles plus P/(h√2) half-diamonds:
/// at most 94.9 % can merge. Greedy pairing gets within a point of that bound with a good
/// toolpath; the matching's η floor (0.6) keeps it from buying pairs with bad quads.
/// Measured 2026-12-13: 94.60 % for both, δ 2.21° (before the lattice alignment: greedy
/// 89.7 %, 9.25°; matching 99.6 %, 15.52°).
#[test]
fn medial_pattern_at_zero_degrees_meets_its_half_diamond_bound() {
    let h = 2f64.sqrt() * 4.0;
    let (area, perimeter) = (150.0f64 * 150.0, 600.0);
    let half_diamonds = perimeter / (h * 2f64.sqrt());
    let bound = 1.0 - half_diamonds / (2.0 * area / (h * h) + half_diamonds);
    let r = uniform_square(0.0, PatternKind::Medial);
    eprintln!("bound {:.2} %", 100.0 * bound);
    for (share, delta) in r {
        assert!(share <= bound + 0.005 && share >= bound - 0.01, "merged {share} vs bound {bound}");
        assert!(delta <= 3.0, "δ {delta}°");
    }
}

/// The uniform square with the lattice at a generic angle to the sides (see
/// [`uniform_square_acceptance`]): a floor against regressions. A random orientation gives
/// δ ≈ 22.5°. Measured 2026-12-13 (greedy / matching: merged, δ): medial 30° (α = 15°, 28
/// leftover = one per row reaching a side, 4 × 7): 98.00 / 98.00 %, 1.75 / 1.75°; dual 30°
/// (α = 30°): 96.27 / 96.27 %, 1.92 / 1.92°. Before the lattice alignment, medial 30°: greedy
/// 93.0 %, 8.87°; matching 99.7 %, 12.62°.
#[test]
fn uniform_square_other_angles() {
    for (pattern, angle, floor) in [(PatternKind::Medial, 30.0, 0.975), (PatternKind::Dual, 30.0, 0.955)] {
        let r = uniform_square(angle, pattern);
        assert!(r[0].0 >= floor && r[1].0 >= floor, "{pattern:?} {angle}°: {r:?}");
        assert!(r[0].1 <= 3.0 && r[1].1 <= 3.0, "{pattern:?} {angle}°: {r:?}");
    }
}

/// Fidelity (docs/pipeline.md §8) of the point, line and gyroid sources on 150 mm squares at a
/// 1.5–6 mm spacing range: the acceptance at 10 mm cells is relative L1 ≤ 10 % and
/// Pearson r ≥ 0.95.
#[test]
fn fidelity_of_dense_patterns() {
    use decayfab::mapping::{MaterialDensity, StrandFamilies};
    for sample in [PaperSample::PointSource, PaperSample::LineSource, PaperSample::Gyroid] {
        let material = MaterialDensity::new(sample.map(), 1.5, 6.0, StrandFamilies::Two).unwrap();
        let r =
            run_pipeline(&sample.shape(), &material, &ConstantField::new(0.0).unwrap(), &PipelineOptions::default(), &mut Progress::none())
                .unwrap();
        let f = &r.metrics.fidelity[1];
        eprintln!(
            "{}: {} points, pattern {:.0} mm, 10 mm cells: L1 {:.3}, r {:.3}; 20 mm: L1 {:.3}, r {:.3}",
            sample.name(),
            r.metrics.points,
            r.metrics.pattern_length_mm,
            f.relative_l1,
            f.pearson_r,
            r.metrics.fidelity[2].relative_l1,
            r.metrics.fidelity[2].pearson_r
        );
        assert_eq!(f.cell_mm, 10.0);
        assert!(f.relative_l1 <= 0.10 && f.pearson_r >= 0.95, "{}: {f:?}", sample.name());
        assert_eq!(r.tour.metrics.jumps, 0);
    }
}

/// Same input → the same bytes whatever the thread count: the whole pipeline (LBG, remeshing
/// alignment, matching, tour, toolpath) on ~30k points, large enough that every parallel stage
/// splits its work into several chunks, in rayon pools of 1, 2 and 3 threads.
#[test]
fn output_bytes_do_not_depend_on_the_thread_count() {
    use decayfab::mapping::{Falloff, MaterialDensity, PointSource, RadialProfile, StrandFamilies};
    use decayfab::pipeline::report_json;
    use decayfab::shape::TargetShape;
    use decayfab::DVec2;
    use std::sync::Arc;
    let shape = TargetShape::square(500.0).unwrap();
    let source = PointSource::new(DVec2::new(200.0, 280.0), RadialProfile::new(420.0).with_falloff(Falloff::Smoothstep)).unwrap();
    let material = MaterialDensity::new(Arc::new(source), 1.5, 4.0, StrandFamilies::Two).unwrap();
    let field = ConstantField::new(30.0).unwrap();
    let run_in = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let r = run_pipeline(&shape, &material, &field, &PipelineOptions::default(), &mut Progress::none()).unwrap();
            let csv = decayfab::export::to_csv(&r.toolpath);
            (r.stipple.points.len(), report_json(&r).unwrap(), csv)
        })
    };
    let one = run_in(1);
    assert!(one.0 > 25_000, "{} points: too few to split the parallel stages", one.0);
    for threads in [2, 3] {
        let other = run_in(threads);
        assert_eq!(other.0, one.0, "{threads} threads: point count");
        assert!(other.1 == one.1, "{threads} threads: the JSON report differs from 1 thread's");
        assert!(other.2 == one.2, "{threads} threads: the toolpath CSV differs from 1 thread's");
    }
}
