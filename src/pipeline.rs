//! The one entry point that runs every stage (docs/pipeline.md §1–8): shape + material density +
//! direction field → points → triangles → aligned triangles → quad-dominant mesh → Eulerian
//! pattern graph → tour → toolpath, with every intermediate and one metrics report.
//!
//! Pattern scale (docs/pipeline.md §6): with the medial graph (default) the mesh is aligned to the
//! field rotated by 45° and dithered with `MeshKind::QuadMedial` (quad edge h = √2·s), so the
//! straight strands run along the field at bead spacing s. With the dual graph the mesh is
//! aligned to the field itself and dithered with `MeshKind::Quad`.
//!
//! Boundary resampling: the rings are resampled at s(x) / max(|cos α|, |sin α|), α the angle
//! between the mesh's cross field and the ring: the gap between the lattice lines that cross the
//! ring (s where the lattice is parallel to it, s√2 at 45°, where every lattice node on the ring
//! is a corner of two half-diamonds). At the plain spacing the 45° case leaves extra, unpairable
//! boundary triangles (uniform square, medial, field 0°: 102 → 72 leftover, the bound is 75).
//!
//! Material budget: when a pattern length is asked for, the dithering budget is corrected by
//! the ratio of asked to achieved pattern length and the stages rerun, up to
//! `budget_iterations` times, until the pattern (one layer, passes excluded) is within
//! `budget_tolerance` of it.

use crate::alignment::{align, AlignOptions, AlignReport, RelocationRule};
use crate::dithering::{dither, CountMode, DitherOptions, MeshKind, Stipple};
use crate::error::{check_range, Error, Result};
use crate::fidelity::{fidelity, Fidelity};
use crate::field::{angle_deviation_rad, DirectionField, Rotated};
use crate::graph::dual_graph;
use crate::graph::medial_graph;
use crate::graph::PatternGraph;
use crate::mapping::MaterialDensity;
use crate::mesh::PolyMesh;
use crate::progress::Progress;
use crate::quadrangulation::{quadrangulate, QuadOptions, QuadReport};
use crate::shape::TargetShape;
use crate::toolpath::{toolpath, Toolpath, ToolpathOptions};
use crate::tour::{tour, Tour, TourOptions};
use crate::triangulation::{triangulate, Triangulation, TriangulationOptions};
use glam::DVec2;

/// Which pattern graph becomes the toolpath.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PatternKind {
    /// Medial graph: Eulerian for any face mix, strands at 45° to the mesh edges.
    #[default]
    Medial,
    /// Dual graph with boundary pairing (and duplicated edges where parity needs them).
    Dual,
}

/// Options of every stage, plus the budget loop. `Default` runs the paper's workflow with the
/// choices documented on each stage.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineOptions {
    pub dither: DitherOptions,
    pub triangulation: TriangulationOptions,
    /// `None` skips alignment (the quads are then paired on the raw Delaunay mesh).
    pub align: Option<AlignOptions>,
    pub quad: QuadOptions,
    pub pattern: PatternKind,
    pub tour: TourOptions,
    pub toolpath: ToolpathOptions,
    /// Pattern length to hit (one layer, extra passes excluded), mm; `None` = as the spacing
    /// range and `dither.count` give.
    pub pattern_length_mm: Option<f64>,
    /// Relative tolerance on the pattern length (default 0.02).
    pub budget_tolerance: f64,
    /// Reruns allowed to hit the pattern length (default 5).
    pub budget_iterations: usize,
    /// Cell sizes of the fidelity report, mm (default 5, 10, 20).
    pub fidelity_cells_mm: Vec<f64>,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions {
            dither: DitherOptions::default().mesh(MeshKind::QuadMedial),
            triangulation: TriangulationOptions::default(),
            // Lattice remeshing + the lattice rule, 4 relaxation rounds (more add little: on the
            // paper's point-source sample at 1.5–6 mm the pattern's δ is 6.6° after 0 rounds,
            // 6.2° after 2, 5.9° after 4, 5.8° after 10). Measured on the uniform 150 mm square
            // (medial, greedy): 89.7 → 94.6 % merged at field 0°, 93.0 → 98.0 % at 30°; toolpath
            // δ 9.3 → 2.1°, 8.9 → 1.8°.
            align: Some(AlignOptions::default().rule(RelocationRule::Lattice).remesh(true).iterations(4)),
            // Quads of quality η ≥ 0.6 only: a leftover triangle costs the medial pattern less
            // than a bad quad (a maximum-cardinality matching buys its last pairs by shifting
            // whole rows of good pairs into parallelograms). Measured: uniform square at 30°,
            // matching 99.1 % merged, δ 8.4° with no floor → 98.0 %, 1.8°; paper samples at
            // 1.5–6 mm, δ 11.4–12.9° → 4.9–7.2° (merged 99.6 → 89–94 %).
            quad: QuadOptions::default().with_min_quality(0.6),
            pattern: PatternKind::Medial,
            tour: TourOptions::default(),
            toolpath: ToolpathOptions::default(),
            pattern_length_mm: None,
            budget_tolerance: 0.02,
            budget_iterations: 5,
            fidelity_cells_mm: vec![5.0, 10.0, 20.0],
        }
    }
}

impl PipelineOptions {
    /// Hit this pattern length (mm, one layer, passes excluded).
    pub fn with_pattern_length(mut self, mm: f64) -> Self {
        self.pattern_length_mm = Some(mm);
        self
    }
    /// Use this pattern graph (also sets the matching dithering mesh kind).
    pub fn with_pattern(mut self, pattern: PatternKind) -> Self {
        self.pattern = pattern;
        self.dither.mesh = match pattern {
            PatternKind::Medial => MeshKind::QuadMedial,
            PatternKind::Dual => MeshKind::Quad,
        };
        self
    }
    /// Dithering options.
    pub fn with_dither(mut self, o: DitherOptions) -> Self {
        self.dither = o;
        self
    }
    /// Alignment options, or `None` to skip the stage.
    pub fn with_align(mut self, o: Option<AlignOptions>) -> Self {
        self.align = o;
        self
    }
    /// Quadrangulation options.
    pub fn with_quad(mut self, o: QuadOptions) -> Self {
        self.quad = o;
        self
    }
    /// Tour options.
    pub fn with_tour(mut self, o: TourOptions) -> Self {
        self.tour = o;
        self
    }
    /// Toolpath options.
    pub fn with_toolpath(mut self, o: ToolpathOptions) -> Self {
        self.toolpath = o;
        self
    }
    /// Checks the pipeline's own fields and every stage's options.
    pub fn validate(&self) -> Result<()> {
        self.dither.validate()?;
        if let Some(a) = &self.align {
            a.validate()?;
        }
        self.quad.validate()?;
        self.toolpath.validate()?;
        if let Some(l) = self.pattern_length_mm {
            crate::error::check_positive("pattern_length_mm", l)?;
        }
        check_range("budget_tolerance", self.budget_tolerance, 1e-6, 1.0)?;
        if self.budget_iterations == 0 || self.budget_iterations > 50 {
            return Err(Error::out_of_range("budget_iterations", self.budget_iterations as f64, 1.0, 50.0));
        }
        for (i, &c) in self.fidelity_cells_mm.iter().enumerate() {
            crate::error::check_positive(&format!("fidelity_cells_mm[{i}]"), c)?;
        }
        Ok(())
    }
}

/// The numbers of one run (docs/pipeline.md §5–8).
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineMetrics {
    pub points: usize,
    pub triangles: usize,
    pub alignment: Option<AlignReport>,
    pub quads: QuadReport,
    pub pattern: PatternKind,
    /// Pattern-graph vertex degrees: `degree_histogram[d]` vertices of degree d.
    pub degree_histogram: Vec<usize>,
    /// Pattern length of one layer (the tour), mm.
    pub pattern_length_mm: f64,
    /// Asked pattern length, if any, and the relative miss.
    pub pattern_length_target_mm: Option<f64>,
    pub pattern_length_error: Option<f64>,
    /// Budget-loop runs.
    pub budget_runs: usize,
    /// Fidelity of the pattern to L(x), per cell size.
    pub fidelity: Vec<Fidelity>,
    /// Length-weighted mean angle deviation δ of the pattern's segments from the field (not
    /// rotated), degrees.
    pub alignment_error_deg: f64,
}

/// Every intermediate of a run.
#[derive(Debug, Clone)]
pub struct PipelineResult {
    pub stipple: Stipple,
    pub triangulation: Triangulation,
    /// The aligned triangle mesh (the triangulation's mesh when alignment is off).
    pub aligned_mesh: PolyMesh,
    pub quad_mesh: PolyMesh,
    pub graph: PatternGraph,
    pub tour: Tour,
    pub toolpath: Toolpath,
    pub metrics: PipelineMetrics,
}

/// Runs every stage on `shape` with material density `material` and direction field `field`.
///
/// Progress is reported across all stages (and budget runs); cancelling returns
/// `Error::Cancelled`. Errors of any stage are returned as they are.
pub fn run_pipeline(
    shape: &TargetShape,
    material: &MaterialDensity,
    field: &dyn DirectionField,
    options: &PipelineOptions,
    progress: &mut Progress,
) -> Result<PipelineResult> {
    options.validate()?;
    let Some(target) = options.pattern_length_mm else {
        return run_once(shape, material, field, options, options.dither.clone(), progress).map(|mut r| {
            r.metrics.budget_runs = 1;
            r
        });
    };
    // The first guess: the pattern is about the material budget.
    let mut budget = target;
    let mut best: Option<PipelineResult> = None;
    let runs = options.budget_iterations;
    for run in 0..runs {
        let dither = options.dither.clone().count(CountMode::MaterialBudget(budget));
        let mut sub = progress.sub(run as f64 / runs as f64, (run + 1) as f64 / runs as f64);
        let mut r = run_once(shape, material, field, options, dither, &mut sub)?;
        let achieved = r.metrics.pattern_length_mm;
        let miss = (achieved - target) / target;
        r.metrics.pattern_length_target_mm = Some(target);
        r.metrics.pattern_length_error = Some(miss);
        r.metrics.budget_runs = run + 1;
        let better = best.as_ref().is_none_or(|b| miss.abs() < b.metrics.pattern_length_error.unwrap().abs());
        if better {
            best = Some(r);
        }
        if miss.abs() <= options.budget_tolerance {
            break;
        }
        // Pattern length grows about linearly with the budget.
        budget *= target / achieved;
    }
    progress.report(1.0)?;
    Ok(best.expect("at least one budget run"))
}

fn run_once(
    shape: &TargetShape,
    material: &MaterialDensity,
    field: &dyn DirectionField,
    options: &PipelineOptions,
    dither_options: DitherOptions,
    progress: &mut Progress,
) -> Result<PipelineResult> {
    let stipple = dither(shape, material, &dither_options, &mut progress.sub(0.0, 0.3))?;
    let density = stipple.density.clone();
    let spacing = |p: DVec2| density.spacing(p);
    // The mesh follows the field rotated by 45° for the medial pattern (its strands run along
    // the mesh diagonals).
    let rotation_deg = match options.pattern {
        PatternKind::Medial => 45.0,
        PatternKind::Dual => 0.0,
    };
    let mesh_field = Rotated::new(field, rotation_deg)?;
    // Boundary pieces as long as the gaps between the lattice lines that cross the boundary
    // (see the module docs).
    let boundary_spacing = |p: DVec2| {
        let b = shape.closest_boundary_point(p);
        let (a, c) = shape.edge(b.edge);
        let t = c - a;
        let alpha = mesh_field.angle_rad(p) - t.y.atan2(t.x);
        let f = alpha.cos().abs().max(alpha.sin().abs());
        if f.is_finite() && f > 0.0 {
            spacing(p) / f
        } else {
            spacing(p)
        }
    };
    let triangulation = triangulate(shape, &stipple.points, &boundary_spacing, &options.triangulation, &mut progress.sub(0.3, 0.35))?;
    let (aligned_mesh, alignment) = match &options.align {
        Some(a) => {
            let r = align(&triangulation.mesh, shape, &mesh_field, &spacing, a, &mut progress.sub(0.35, 0.7))?;
            (r.mesh, Some(r.report))
        }
        None => (triangulation.mesh.clone(), None),
    };
    let quads = quadrangulate(&aligned_mesh, &mesh_field, &options.quad, &mut progress.sub(0.7, 0.8))?;
    let (graph, degree_histogram) = match options.pattern {
        PatternKind::Medial => {
            let m = medial_graph(&quads.mesh)?;
            (m.graph, m.degree_histogram)
        }
        PatternKind::Dual => {
            let d = dual_graph(&quads.mesh)?;
            (d.graph, d.degree_histogram)
        }
    };
    let tour = tour(&graph, &options.tour, &mut progress.sub(0.8, 0.95))?;
    let path = toolpath(&graph, &tour, shape, &options.toolpath, &mut progress.sub(0.95, 1.0))?;
    let circuits: Vec<Vec<DVec2>> =
        (0..tour.circuit_count()).map(|c| tour.closed_vertices(c).into_iter().map(|v| graph.positions[v as usize]).collect()).collect();
    let target_l = |p: DVec2| density.length_density(p);
    let fidelity = fidelity(shape, &circuits, &target_l, &options.fidelity_cells_mm)?;
    let alignment_error_deg = length_weighted_deviation_deg(&circuits, field);
    let metrics = PipelineMetrics {
        points: stipple.points.len(),
        triangles: triangulation.mesh.num_faces(),
        alignment,
        quads: quads.report.clone(),
        pattern: options.pattern,
        degree_histogram,
        pattern_length_mm: tour.metrics.length_mm,
        pattern_length_target_mm: None,
        pattern_length_error: None,
        budget_runs: 0,
        fidelity,
        alignment_error_deg,
    };
    Ok(PipelineResult { stipple, triangulation, aligned_mesh, quad_mesh: quads.mesh, graph, tour, toolpath: path, metrics })
}

/// The run's JSON report: the toolpath document of [`crate::export::to_json`] (toolpath metrics
/// per layer, toolpath options, tour metrics) with one more top-level entry `"pipeline"` holding
/// the [`PipelineMetrics`]: counts, pattern kind and length (target and relative error when a
/// target was given, else null), budget runs, degree histogram, alignment error, the quad
/// report, the alignment summary (null when alignment was off) and fidelity per cell size.
pub fn report_json(result: &PipelineResult) -> Result<String> {
    use crate::export::JsonValue;
    let m = &result.metrics;
    let q = &m.quads;
    let quads = JsonValue::object([
        ("method", JsonValue::from(format!("{:?}", q.method).to_lowercase())),
        ("input_triangles", q.input_triangles.into()),
        ("quads", q.quads.into()),
        ("leftover_triangles", q.leftover_triangles.into()),
        ("merged_share", q.merged_share.into()),
        ("quality_mean", q.quality_mean.into()),
        ("quality_min", q.quality_min.into()),
        ("edge_delta_mean_deg", q.edge_delta_mean_deg.into()),
        ("edge_delta_max_deg", q.edge_delta_max_deg.into()),
    ]);
    let alignment = m.alignment.as_ref().map_or(JsonValue::Null, |a| {
        JsonValue::object([
            ("before_mean_two_best_deviation_deg", a.before.mean_two_best_deviation_deg.into()),
            ("after_mean_two_best_deviation_deg", a.after.mean_two_best_deviation_deg.into()),
            ("flips", a.flips.into()),
            ("iterations", a.iterations.into()),
            ("singularities", a.singularities.len().into()),
        ])
    });
    let fidelity = m
        .fidelity
        .iter()
        .map(|f| {
            JsonValue::object([
                ("cell_mm", f.cell_mm.into()),
                ("cells", f.cells.into()),
                ("relative_l1", f.relative_l1.into()),
                ("max_abs_error", f.max_abs_error.into()),
                ("pearson_r", f.pearson_r.into()),
                ("compared_length_mm", f.compared_length_mm.into()),
            ])
        })
        .collect();
    let pattern = match m.pattern {
        PatternKind::Medial => "medial",
        PatternKind::Dual => "dual",
    };
    let pipeline = JsonValue::object([
        ("points", m.points.into()),
        ("triangles", m.triangles.into()),
        ("pattern", pattern.into()),
        ("degree_histogram", JsonValue::Array(m.degree_histogram.iter().map(|&n| n.into()).collect())),
        ("pattern_length_mm", m.pattern_length_mm.into()),
        ("pattern_length_target_mm", m.pattern_length_target_mm.into()),
        ("pattern_length_error", m.pattern_length_error.into()),
        ("budget_runs", m.budget_runs.into()),
        ("alignment_error_deg", m.alignment_error_deg.into()),
        ("quads", quads),
        ("alignment", alignment),
        ("fidelity", JsonValue::Array(fidelity)),
    ]);
    crate::export::to_json(&result.toolpath, Some(&result.tour.metrics), &[("pipeline", pipeline)])
}

/// Length-weighted mean δ (degrees) of the segments of `polylines` against `field`, evaluated
/// at each segment's midpoint.
pub fn length_weighted_deviation_deg(polylines: &[Vec<DVec2>], field: &dyn DirectionField) -> f64 {
    let (mut sum, mut total) = (0.0, 0.0);
    for p in polylines {
        for w in p.windows(2) {
            let d = w[1] - w[0];
            let len = d.length();
            if len > 0.0 {
                let theta = field.angle_rad(0.5 * (w[0] + w[1]));
                sum += len * angle_deviation_rad(d.y.atan2(d.x), theta).to_degrees();
                total += len;
            }
        }
    }
    if total > 0.0 {
        sum / total
    } else {
        f64::NAN
    }
}
