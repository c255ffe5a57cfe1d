//! Stage 8 — the toolpath (docs/pipeline.md §8): the tour as a layered, printable path in mm.
//!
//! # What [`toolpath`] builds
//! 1. **Pattern.** Each closed circuit of the [`Tour`] becomes one closed polyline through the
//!    graph's vertex positions (edges are straight). Circuit order and seams: the first circuit
//!    is the one holding the tour vertex nearest [`ToolpathOptions::start_near_mm`] (default:
//!    the shape's bounding-box minimum corner), rotated to start there; each next circuit is the
//!    unvisited one holding the vertex nearest the previous circuit's end, rotated to start at
//!    it. Ties → lower circuit index, then earlier position in the circuit. Rotating a closed
//!    circuit keeps every transition, so the tour's turn metrics still hold.
//! 2. **Extra pass** ([`ExtraPass`]): the shape's bounding box, or its perimeter (outer ring,
//!    optionally the holes), printed after the pattern in every layer, as in the paper. Each ring
//!    is a closed polyline ordered and rotated the same greedy way from where the pattern ends.
//! 3. **Corner smoothing** ([`smooth::smooth_corners`]) within `smoothing_tolerance_mm`
//!    (Hausdorff distance to the unsmoothed path; 0 = off), applied to pattern and pass loops.
//!    A smoothed closed loop starts at its seam fillet's outgoing tangent point.
//! 4. **Resampling** (`step_mm`, then `max_segment_mm`): adds points on the segments only.
//! 5. **Layers**: `layers` copies at `z = nozzle_height_mm + i·layer_height_mm`; with
//!    `alternate_direction` the odd layers run every loop backwards (same seams). Consecutive
//!    extrusion segments are joined by straight [`SegmentKind::Travel`] segments (omitted when
//!    they would have zero length); a layer after the first starts with the travel from where
//!    the previous layer ended (xy only: the z step is not a segment and takes no time).
//!
//! Print time = extruded length / `speed_mm_s` + travel length / `travel_speed_mm_s`.
//!
//! Determinism: no randomness, no parallelism, documented tie-breaks.
//! Cost: `O(k·E)` for ordering `k` circuits of `E` edges in all, linear in the output otherwise.

pub mod resample;
pub mod smooth;

use crate::error::{check_finite, Error, Result};
use crate::graph::PatternGraph;
use crate::grid::polyline_length;
use crate::progress::Progress;
use crate::shape::TargetShape;
use crate::tour::Tour;
use glam::DVec2;

/// Default print speed: 5 m/min = 83.33 mm/s (the paper's ABB IRB 4600 setting).
pub const DEFAULT_SPEED_MM_S: f64 = 5000.0 / 60.0;
/// Default travel speed: the print speed (a robot arm moves at one programmed speed).
pub const DEFAULT_TRAVEL_SPEED_MM_S: f64 = DEFAULT_SPEED_MM_S;
/// Default extruder pressure (the paper's pneumatic extruder).
pub const DEFAULT_PRESSURE_PSI: f64 = 40.0;
/// Default number of layers (the paper prints two).
pub const DEFAULT_LAYERS: usize = 2;
/// Default layer height, mm.
pub const DEFAULT_LAYER_HEIGHT_MM: f64 = 1.0;
/// Default nozzle height of the first layer above the bed, mm.
pub const DEFAULT_NOZZLE_HEIGHT_MM: f64 = 1.0;
/// Most layers accepted.
pub const MAX_LAYERS: usize = 10_000;
/// Most points accepted in a whole toolpath (guards tiny resampling steps).
pub const MAX_POINTS: usize = 50_000_000;

/// Extra closed pass printed after the pattern in each layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExtraPass {
    /// Pattern only.
    #[default]
    None,
    /// The shape's bounding box, `2(W + H)` long.
    BoundingBox,
    /// The shape's outer ring; with `holes`, each hole ring too.
    Perimeter { holes: bool },
}

/// Options for [`toolpath`]. Lengths mm, speeds mm/s.
#[derive(Debug, Clone, PartialEq)]
pub struct ToolpathOptions {
    /// Number of layers, `1..=MAX_LAYERS`; default 2.
    pub layers: usize,
    /// Layer height, > 0; default 1.0 mm.
    pub layer_height_mm: f64,
    /// Nozzle height of the first layer above the bed, ≥ 0; default 1.0 mm. Layer `i` is at
    /// `nozzle_height_mm + i·layer_height_mm`.
    pub nozzle_height_mm: f64,
    /// Run odd layers backwards; default false.
    pub alternate_direction: bool,
    /// Extra pass after the pattern; default none.
    pub extra_pass: ExtraPass,
    /// Start at the tour vertex nearest this point; default `None` = the shape's bbox min corner.
    pub start_near_mm: Option<DVec2>,
    /// Corner smoothing tolerance (Hausdorff distance), ≥ 0; 0 (default) = off.
    pub smoothing_tolerance_mm: f64,
    /// Points at every multiple of this arc length (corners kept), > 0; default off.
    pub step_mm: Option<f64>,
    /// Longest segment after resampling, > 0; default off.
    pub max_segment_mm: Option<f64>,
    /// Print speed, > 0; default 83.33 mm/s.
    pub speed_mm_s: f64,
    /// Travel speed, > 0; default = print speed.
    pub travel_speed_mm_s: f64,
    /// Extruder pressure, ≥ 0; default 40 PSI. Recorded for the exports; does not change the path.
    pub pressure_psi: f64,
}

impl Default for ToolpathOptions {
    fn default() -> Self {
        ToolpathOptions {
            layers: DEFAULT_LAYERS,
            layer_height_mm: DEFAULT_LAYER_HEIGHT_MM,
            nozzle_height_mm: DEFAULT_NOZZLE_HEIGHT_MM,
            alternate_direction: false,
            extra_pass: ExtraPass::None,
            start_near_mm: None,
            smoothing_tolerance_mm: 0.0,
            step_mm: None,
            max_segment_mm: None,
            speed_mm_s: DEFAULT_SPEED_MM_S,
            travel_speed_mm_s: DEFAULT_TRAVEL_SPEED_MM_S,
            pressure_psi: DEFAULT_PRESSURE_PSI,
        }
    }
}

impl ToolpathOptions {
    /// Number of layers.
    pub fn with_layers(mut self, n: usize) -> Self {
        self.layers = n;
        self
    }
    /// Layer height, mm.
    pub fn with_layer_height(mut self, mm: f64) -> Self {
        self.layer_height_mm = mm;
        self
    }
    /// First-layer nozzle height, mm.
    pub fn with_nozzle_height(mut self, mm: f64) -> Self {
        self.nozzle_height_mm = mm;
        self
    }
    /// Run odd layers backwards.
    pub fn with_alternate_direction(mut self, on: bool) -> Self {
        self.alternate_direction = on;
        self
    }
    /// Extra pass after the pattern.
    pub fn with_extra_pass(mut self, pass: ExtraPass) -> Self {
        self.extra_pass = pass;
        self
    }
    /// Start at the tour vertex nearest `p` (mm).
    pub fn with_start_near(mut self, p: DVec2) -> Self {
        self.start_near_mm = Some(p);
        self
    }
    /// Corner smoothing tolerance, mm (0 = off).
    pub fn with_smoothing(mut self, tolerance_mm: f64) -> Self {
        self.smoothing_tolerance_mm = tolerance_mm;
        self
    }
    /// Fixed resampling step, mm.
    pub fn with_step(mut self, mm: f64) -> Self {
        self.step_mm = Some(mm);
        self
    }
    /// Longest segment, mm.
    pub fn with_max_segment(mut self, mm: f64) -> Self {
        self.max_segment_mm = Some(mm);
        self
    }
    /// Print speed, mm/s.
    pub fn with_speed(mut self, mm_s: f64) -> Self {
        self.speed_mm_s = mm_s;
        self
    }
    /// Travel speed, mm/s.
    pub fn with_travel_speed(mut self, mm_s: f64) -> Self {
        self.travel_speed_mm_s = mm_s;
        self
    }
    /// Extruder pressure, PSI.
    pub fn with_pressure(mut self, psi: f64) -> Self {
        self.pressure_psi = psi;
        self
    }

    /// Checks every field; errors name it (`options.<field>`).
    pub fn validate(&self) -> Result<()> {
        if self.layers == 0 || self.layers > MAX_LAYERS {
            return Err(Error::out_of_range("options.layers", self.layers as f64, 1.0, MAX_LAYERS as f64));
        }
        positive("options.layer_height_mm", self.layer_height_mm)?;
        non_negative("options.nozzle_height_mm", self.nozzle_height_mm)?;
        non_negative("options.smoothing_tolerance_mm", self.smoothing_tolerance_mm)?;
        if let Some(s) = self.step_mm {
            positive("options.step_mm", s)?;
        }
        if let Some(s) = self.max_segment_mm {
            positive("options.max_segment_mm", s)?;
        }
        positive("options.speed_mm_s", self.speed_mm_s)?;
        positive("options.travel_speed_mm_s", self.travel_speed_mm_s)?;
        non_negative("options.pressure_psi", self.pressure_psi)?;
        if let Some(p) = self.start_near_mm {
            check_finite("options.start_near_mm.x", p.x)?;
            check_finite("options.start_near_mm.y", p.y)?;
        }
        let top = self.nozzle_height_mm + (self.layers - 1) as f64 * self.layer_height_mm;
        check_finite("options.layer_height_mm (top layer z)", top)?;
        Ok(())
    }
}

fn positive(name: &str, v: f64) -> Result<()> {
    check_finite(name, v)?;
    if !(v > 0.0) {
        return Err(Error::invalid(name, format!("must be > 0, got {v}")));
    }
    Ok(())
}

fn non_negative(name: &str, v: f64) -> Result<()> {
    check_finite(name, v)?;
    if v < 0.0 {
        return Err(Error::invalid(name, format!("must be ≥ 0, got {v}")));
    }
    Ok(())
}

/// What a segment does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// Extruding the tour.
    Pattern,
    /// Extruding the extra pass.
    Pass,
    /// Moving with the extruder off.
    Travel,
}

impl SegmentKind {
    /// True for `Pattern` and `Pass`.
    pub fn is_extrusion(self) -> bool {
        !matches!(self, SegmentKind::Travel)
    }
    /// Lower-case name used by the exports: `pattern`, `pass`, `travel`.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Pattern => "pattern",
            SegmentKind::Pass => "pass",
            SegmentKind::Travel => "travel",
        }
    }
}

/// One continuous move: ≥ 2 points (mm, xy) of one kind.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub points: Vec<DVec2>,
    pub kind: SegmentKind,
}

impl Segment {
    /// Length, mm.
    pub fn length(&self) -> f64 {
        polyline_length(&self.points)
    }
}

/// One layer: its height and its segments in print order, each starting where the previous ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Nozzle height, mm.
    pub z_mm: f64,
    pub segments: Vec<Segment>,
}

/// Measurements of one layer.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LayerMetrics {
    pub z_mm: f64,
    pub pattern_length_mm: f64,
    pub pass_length_mm: f64,
    pub travel_length_mm: f64,
    /// Pattern + pass.
    pub extruded_mm: f64,
    /// extruded / speed + travel / travel speed.
    pub print_time_s: f64,
    pub segments: usize,
    pub points: usize,
}

impl LayerMetrics {
    /// The counts, then the values, that the layer's segments determine (what
    /// [`Toolpath::validate`] compares with a recomputation).
    fn counts(&self) -> [usize; 2] {
        [self.segments, self.points]
    }
    fn values(&self) -> [f64; 6] {
        [self.z_mm, self.pattern_length_mm, self.pass_length_mm, self.travel_length_mm, self.extruded_mm, self.print_time_s]
    }
}

/// Measurements of a toolpath (all layers unless the name says otherwise).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ToolpathMetrics {
    pub layers: usize,
    pub pattern_length_mm: f64,
    pub pass_length_mm: f64,
    pub travel_length_mm: f64,
    /// Pattern + pass over all layers.
    pub total_extruded_mm: f64,
    /// `total_extruded_mm / speed`.
    pub extrusion_time_s: f64,
    /// `travel_length_mm / travel speed`.
    pub travel_time_s: f64,
    /// `extrusion_time_s + travel_time_s`.
    pub print_time_s: f64,
    pub segment_count: usize,
    pub extrusion_segment_count: usize,
    pub travel_segment_count: usize,
    pub point_count: usize,
    /// Largest turn of any extrusion loop before smoothing, degrees (seams included).
    pub input_max_turn_deg: f64,
    /// Largest turn of any extrusion segment of the output, degrees (seams of closed loops included).
    pub max_turn_deg: f64,
    /// Corners replaced by fillets, per layer.
    pub smoothed_corners: usize,
    /// Largest deviation bound of a fillet, mm (≤ the smoothing tolerance; 0 when off).
    pub max_smoothing_deviation_mm: f64,
    /// Longest segment between consecutive points of an extrusion segment, mm.
    pub max_segment_length_mm: f64,
    /// Per layer, bottom up.
    pub per_layer: Vec<LayerMetrics>,
}

impl ToolpathMetrics {
    /// The counts, then the values, that the layers determine (all but the input turn, the
    /// smoothed corners and the smoothing deviation, which describe the input and the smoothing).
    fn counts(&self) -> [usize; 5] {
        [self.layers, self.segment_count, self.extrusion_segment_count, self.travel_segment_count, self.point_count]
    }
    fn values(&self) -> [f64; 9] {
        [
            self.pattern_length_mm,
            self.pass_length_mm,
            self.travel_length_mm,
            self.total_extruded_mm,
            self.extrusion_time_s,
            self.travel_time_s,
            self.print_time_s,
            self.max_turn_deg,
            self.max_segment_length_mm,
        ]
    }
}

/// A toolpath as flat per-point arrays ([`Toolpath::point_arrays`]), `n = point_count()`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointArrays {
    /// `3n`: x, y, z of each point, mm (z = the layer's nozzle height).
    pub xyz: Vec<f64>,
    /// `n`: layer index of each point, from 0 at the bottom.
    pub layer: Vec<u32>,
    /// `n`: index of each point's segment, counted from 0 across all layers.
    pub segment: Vec<u32>,
    /// `n`: kind of each point's segment (extrusion for `Pattern` and `Pass`).
    pub kind: Vec<SegmentKind>,
}

/// The printable path. `options` are the ones it was built with (the exports read speeds from it).
#[derive(Debug, Clone, PartialEq)]
pub struct Toolpath {
    pub layers: Vec<Layer>,
    pub metrics: ToolpathMetrics,
    pub options: ToolpathOptions,
}

impl Toolpath {
    /// Total number of points over all segments of all layers (shared end points count once per segment).
    pub fn point_count(&self) -> usize {
        self.layers.iter().flat_map(|l| &l.segments).map(|s| s.points.len()).sum()
    }

    /// The points as flat per-point arrays in print order: the rows of the CSV export (a point
    /// shared by two consecutive segments appears once per segment). `O(points)`.
    pub fn point_arrays(&self) -> PointArrays {
        let n = self.point_count();
        let mut a = PointArrays {
            xyz: Vec::with_capacity(3 * n),
            layer: Vec::with_capacity(n),
            segment: Vec::with_capacity(n),
            kind: Vec::with_capacity(n),
        };
        let mut segment = 0u32;
        for (li, layer) in self.layers.iter().enumerate() {
            for s in &layer.segments {
                for p in &s.points {
                    a.xyz.extend_from_slice(&[p.x, p.y, layer.z_mm]);
                    a.layer.push(li as u32);
                    a.segment.push(segment);
                    a.kind.push(s.kind);
                }
                segment += 1;
            }
        }
        a
    }

    /// Checks the invariants: valid options, ≥ 1 layer, finite strictly increasing z, every
    /// segment ≥ 2 finite points and positive length, every segment (also across layers)
    /// starting exactly where the previous one ended, and every metric that the layers determine
    /// equal to a recomputation (counts exactly, the rest to 1e-9 relative); the three that they
    /// do not (input turn, smoothed corners, smoothing deviation) finite and ≥ 0. The exports
    /// call it first, since the fields are public.
    pub fn validate(&self) -> Result<()> {
        self.options.validate().map_err(|e| e.prefixed("toolpath."))?;
        if self.layers.is_empty() {
            return Err(Error::invalid("toolpath", "no layers"));
        }
        let mut prev_end: Option<DVec2> = None;
        for (li, layer) in self.layers.iter().enumerate() {
            if !layer.z_mm.is_finite() || (li > 0 && !(layer.z_mm > self.layers[li - 1].z_mm)) {
                return Err(Error::invalid("toolpath", format!("layer {li} z = {} not finite or not above the layer below", layer.z_mm)));
            }
            if layer.segments.is_empty() {
                return Err(Error::invalid("toolpath", format!("layer {li} has no segments")));
            }
            for (si, s) in layer.segments.iter().enumerate() {
                if let Some(i) = s.points.iter().position(|p| !p.is_finite()) {
                    return Err(Error::invalid("toolpath", format!("layer {li} segment {si} point {i} is not finite")));
                }
                if s.points.len() < 2 || !(s.length() > 0.0) {
                    return Err(Error::invalid("toolpath", format!("layer {li} segment {si} is empty")));
                }
                if let Some(e) = prev_end {
                    if s.points[0] != e {
                        return Err(Error::invalid(
                            "toolpath",
                            format!("layer {li} segment {si} does not start where the previous segment ended"),
                        ));
                    }
                }
                prev_end = s.points.last().copied();
            }
        }
        let m = &self.metrics;
        let again = measure(&self.layers, &self.options, m.input_max_turn_deg, m.smoothed_corners, m.max_smoothing_deviation_mm);
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0));
        if again.counts() != m.counts()
            || !close(&again.values(), &m.values())
            || again.per_layer.len() != m.per_layer.len()
            || !again.per_layer.iter().zip(&m.per_layer).all(|(a, b)| a.counts() == b.counts() && close(&a.values(), &b.values()))
        {
            return Err(Error::invalid("toolpath", "metrics do not match the layers"));
        }
        if !(m.input_max_turn_deg >= 0.0
            && m.input_max_turn_deg.is_finite()
            && m.max_smoothing_deviation_mm >= 0.0
            && m.max_smoothing_deviation_mm.is_finite())
        {
            return Err(Error::invalid("toolpath", "input_max_turn_deg or max_smoothing_deviation_mm is negative or not finite"));
        }
        Ok(())
    }
}

/// Builds the toolpath of `tour` over `graph` (see the module documentation).
///
/// Inputs: `graph` (positions in mm) and a `tour` of it with ≥ 1 circuit; `shape` (the extra
/// pass and the default start corner); `options`. Output: `options.layers` layers.
/// Errors: bad options (`InvalidArgument`/`NonFinite`/`OutOfRange` naming the field); a tour
/// that does not fit the graph or has no edges (`InvalidArgument` "tour"); a graph whose edges
/// in the tour end at missing vertices or non-finite positions (`InvalidArgument` "graph"); more than
/// [`MAX_POINTS`] points (`OutOfRange`); `Cancelled`.
pub fn toolpath(
    graph: &PatternGraph,
    tour: &Tour,
    shape: &TargetShape,
    options: &ToolpathOptions,
    progress: &mut Progress,
) -> Result<Toolpath> {
    options.validate()?;
    check_tour(graph, tour)?;
    progress.report(0.0)?;

    // 1. Pattern loops in print order.
    let loops: Vec<Vec<DVec2>> = (0..tour.circuit_count())
        .map(|c| {
            let r = tour.circuit_offsets[c] as usize..tour.circuit_offsets[c + 1] as usize;
            tour.vertices[r].iter().map(|&v| graph.positions[v as usize]).collect()
        })
        .collect();
    let start = options.start_near_mm.unwrap_or(shape.bbox().min);
    let raw_pattern = order_loops(loops, start);
    // 2. Extra pass rings (ordered after smoothing, from where the pattern ends).
    let rings: Vec<Vec<DVec2>> = match options.extra_pass {
        ExtraPass::None => Vec::new(),
        ExtraPass::BoundingBox => {
            let b = shape.bbox();
            vec![vec![b.min, DVec2::new(b.max.x, b.min.y), b.max, DVec2::new(b.min.x, b.max.y)]]
        }
        ExtraPass::Perimeter { holes } => {
            let n = if holes { shape.ring_count() } else { 1 };
            (0..n).map(|r| shape.ring(r).to_vec()).collect()
        }
    };

    // Point budget before any resampling.
    let raw_len: f64 = raw_pattern.iter().map(|l| polyline_length(l)).sum::<f64>() + rings.iter().map(|r| ring_len(r)).sum::<f64>();
    let raw_pts: usize = raw_pattern.iter().map(|l| l.len()).sum::<usize>() + rings.iter().map(|r| r.len() + 1).sum::<usize>();
    let finest = options.step_mm.into_iter().chain(options.max_segment_mm).fold(f64::INFINITY, f64::min);
    // Smoothing replaces a corner by at most a few arc points; without it points pass through.
    let per_point = if options.smoothing_tolerance_mm > 0.0 { 8.0 } else { 1.0 };
    let estimate = (raw_pts as f64 * per_point + raw_len / finest) * options.layers as f64;
    if !(estimate <= MAX_POINTS as f64) {
        return Err(Error::out_of_range(
            "estimated toolpath points (options.step_mm / max_segment_mm / layers)",
            estimate,
            0.0,
            MAX_POINTS as f64,
        ));
    }
    progress.report(0.2)?;

    let mut input_max_turn = raw_pattern.iter().map(|l| smooth::max_turn_deg(l)).fold(0.0, f64::max);
    let mut corners = 0;
    let mut max_dev: f64 = 0.0;
    let mut finish = |l: Vec<DVec2>| -> Vec<DVec2> {
        let (mut l, st) = smooth::smooth_corners(&l, options.smoothing_tolerance_mm);
        corners += st.corners;
        max_dev = max_dev.max(st.max_deviation_mm);
        if let Some(s) = options.step_mm {
            l = resample::resample_step(&l, s);
        }
        if let Some(s) = options.max_segment_mm {
            l = resample::resample_max_segment(&l, s);
        }
        l
    };
    let pattern: Vec<Vec<DVec2>> = raw_pattern.into_iter().map(&mut finish).collect();
    let pattern_end = pattern.last().and_then(|l| l.last()).copied().unwrap_or(start);
    let raw_pass = order_loops(rings, pattern_end);
    input_max_turn = raw_pass.iter().map(|l| smooth::max_turn_deg(l)).fold(input_max_turn, f64::max);
    let pass: Vec<Vec<DVec2>> = raw_pass.into_iter().map(&mut finish).collect();
    progress.report(0.6)?;

    // 3. Layers.
    let mut layers = Vec::with_capacity(options.layers);
    let mut pos: Option<DVec2> = None;
    for li in 0..options.layers {
        let reverse = options.alternate_direction && li % 2 == 1;
        let mut segments = Vec::new();
        let extrusions = pattern.iter().map(|l| (l, SegmentKind::Pattern)).chain(pass.iter().map(|l| (l, SegmentKind::Pass)));
        for (l, kind) in extrusions {
            let mut pts = l.clone();
            if reverse {
                pts.reverse();
            }
            if let Some(p) = pos {
                if p != pts[0] {
                    segments.push(Segment { points: vec![p, pts[0]], kind: SegmentKind::Travel });
                }
            }
            pos = pts.last().copied();
            segments.push(Segment { points: pts, kind });
        }
        layers.push(Layer { z_mm: options.nozzle_height_mm + li as f64 * options.layer_height_mm, segments });
        if li % 64 == 63 {
            progress.report(0.6 + 0.4 * li as f64 / options.layers as f64)?;
        }
    }
    let metrics = measure(&layers, options, input_max_turn, corners, max_dev);
    progress.report(1.0)?;
    Ok(Toolpath { layers, metrics, options: options.clone() })
}

fn ring_len(r: &[DVec2]) -> f64 {
    polyline_length(r) + r.last().zip(r.first()).map_or(0.0, |(a, b)| a.distance(*b))
}

/// Checks that `tour` walks `graph`: offsets well formed, ≥ 1 circuit, vertex ids in range,
/// `vertices[i]` the tail of `steps[i]`, and each step arriving where the next leaves.
fn check_tour(graph: &PatternGraph, tour: &Tour) -> Result<()> {
    let bad = |m: String| Err(Error::invalid("tour", m));
    let o = &tour.circuit_offsets;
    if tour.circuit_count() == 0 || tour.steps.is_empty() {
        return bad("has no circuits (a graph without edges has no toolpath)".into());
    }
    if o[0] != 0
        || *o.last().unwrap() as usize != tour.steps.len()
        || tour.vertices.len() != tour.steps.len()
        || o.windows(2).any(|w| w[0] >= w[1])
    {
        return bad("circuit offsets, steps and vertices do not agree".into());
    }
    // In parallel; if anything is wrong, the sequential pass below names the first problem.
    // The graph's fields are public: the ends of every edge used must be vertices with finite
    // positions (the path is read from them).
    let n = graph.vertex_count();
    let vertex_ok = |v: u32| (v as usize) < n && graph.positions[v as usize].is_finite();
    use rayon::prelude::*;
    let fine = (0..tour.circuit_count()).all(|c| {
        let steps = tour.circuit(c);
        (0..steps.len()).into_par_iter().with_min_len(1 << 14).all(|i| {
            let s = steps[i];
            if s.edge as usize >= graph.edge_count() {
                return false;
            }
            let next = steps[(i + 1) % steps.len()];
            let (from, to) = (s.from(graph), s.to(graph));
            vertex_ok(from)
                && vertex_ok(to)
                && next.edge < graph.edge_count() as u32
                && to == next.from(graph)
                && tour.vertices[o[c] as usize + i] == from
        })
    });
    if fine {
        return Ok(());
    }
    for c in 0..tour.circuit_count() {
        let steps = tour.circuit(c);
        for (i, s) in steps.iter().enumerate() {
            if s.edge as usize >= graph.edge_count() {
                return bad(format!("step {i} of circuit {c} uses edge {} of a graph with {} edges", s.edge, graph.edge_count()));
            }
            if let Some(v) = [s.from(graph), s.to(graph)].into_iter().find(|&v| !vertex_ok(v)) {
                return Err(Error::invalid(
                    "graph",
                    format!("edge {} (step {i} of circuit {c}) ends at vertex {v}, which is out of range or not finite", s.edge),
                ));
            }
            let next = steps[(i + 1) % steps.len()];
            if s.to(graph) != next.from(graph) || tour.vertices[o[c] as usize + i] != s.from(graph) {
                return bad(format!("circuit {c} breaks after step {i}: the tour is not a walk of this graph"));
            }
        }
    }
    Ok(())
}

/// Greedy order of closed loops (open rings, no repeated point): the loop holding the point
/// nearest `from` first, rotated to start there and closed; then from its end, and so on.
/// Ties → lower loop index, then lower position.
fn order_loops(mut loops: Vec<Vec<DVec2>>, from: DVec2) -> Vec<Vec<DVec2>> {
    let mut out = Vec::with_capacity(loops.len());
    let mut left: Vec<usize> = (0..loops.len()).filter(|&i| !loops[i].is_empty()).collect();
    let mut cur = from;
    while !left.is_empty() {
        let mut best = (f64::INFINITY, 0usize, 0usize);
        for (k, &i) in left.iter().enumerate() {
            for (j, p) in loops[i].iter().enumerate() {
                let d = p.distance_squared(cur);
                if d < best.0 {
                    best = (d, k, j);
                }
            }
        }
        let (_, k, j) = best;
        let i = left.remove(k);
        let mut l = std::mem::take(&mut loops[i]);
        l.rotate_left(j);
        l.push(l[0]);
        cur = l[0];
        out.push(l);
    }
    out
}

/// Recomputes the length, time and count metrics of `layers`.
fn measure(layers: &[Layer], options: &ToolpathOptions, input_max_turn_deg: f64, smoothed_corners: usize, max_dev: f64) -> ToolpathMetrics {
    let mut m = ToolpathMetrics {
        layers: layers.len(),
        input_max_turn_deg,
        smoothed_corners,
        max_smoothing_deviation_mm: max_dev,
        ..Default::default()
    };
    for layer in layers {
        let mut lm = LayerMetrics { z_mm: layer.z_mm, segments: layer.segments.len(), ..Default::default() };
        for s in &layer.segments {
            let len = s.length();
            lm.points += s.points.len();
            match s.kind {
                SegmentKind::Pattern => lm.pattern_length_mm += len,
                SegmentKind::Pass => lm.pass_length_mm += len,
                SegmentKind::Travel => lm.travel_length_mm += len,
            }
            if s.kind.is_extrusion() {
                m.extrusion_segment_count += 1;
                m.max_turn_deg = m.max_turn_deg.max(smooth::max_turn_deg(&s.points));
                // The largest of the same values in any order.
                use rayon::prelude::*;
                let longest = s.points.par_windows(2).with_min_len(1 << 14).map(|w| w[0].distance(w[1])).reduce(|| 0.0, f64::max);
                m.max_segment_length_mm = m.max_segment_length_mm.max(longest);
            } else {
                m.travel_segment_count += 1;
            }
        }
        lm.extruded_mm = lm.pattern_length_mm + lm.pass_length_mm;
        lm.print_time_s = lm.extruded_mm / options.speed_mm_s + lm.travel_length_mm / options.travel_speed_mm_s;
        m.pattern_length_mm += lm.pattern_length_mm;
        m.pass_length_mm += lm.pass_length_mm;
        m.travel_length_mm += lm.travel_length_mm;
        m.segment_count += lm.segments;
        m.point_count += lm.points;
        m.per_layer.push(lm);
    }
    m.total_extruded_mm = m.pattern_length_mm + m.pass_length_mm;
    m.extrusion_time_s = m.total_extruded_mm / options.speed_mm_s;
    m.travel_time_s = m.travel_length_mm / options.travel_speed_mm_s;
    m.print_time_s = m.extrusion_time_s + m.travel_time_s;
    m
}

#[cfg(test)]
mod tests {
    use super::resample::{resample_max_segment, resample_step};
    use super::smooth::{max_turn_deg, smooth_corners};
    use super::*;

    fn square() -> Vec<DVec2> {
        vec![DVec2::ZERO, DVec2::X * 10.0, DVec2::splat(10.0), DVec2::Y * 10.0, DVec2::ZERO]
    }

    #[test]
    fn fillets_stay_within_tolerance_and_lower_the_turn() {
        let (s, st) = smooth_corners(&square(), 0.5);
        assert_eq!(st.corners, 4);
        assert!(st.max_deviation_mm <= 0.5 + 1e-12);
        assert_eq!(s.first(), s.last());
        assert!(max_turn_deg(&s) <= 45.0 + 1e-9, "{}", max_turn_deg(&s));
        // Each corner's midpoint is 0.75·tol·… from the corner at most: check the corner (10, 10).
        let d = s.iter().map(|p| p.distance(DVec2::splat(10.0))).fold(f64::INFINITY, f64::min);
        assert!(d <= 0.5 && d > 0.1, "{d}");
        let (same, st0) = smooth_corners(&square(), 0.0);
        assert_eq!(same, square());
        assert_eq!(st0.corners, 0);
    }

    #[test]
    fn resampling_keeps_points_and_bounds_segments() {
        let sq = square();
        for r in [resample_max_segment(&sq, 3.0), resample_step(&sq, 3.0)] {
            for p in &sq {
                assert!(r.contains(p));
            }
            assert!(r.windows(2).all(|w| w[0].distance(w[1]) <= 3.0 + 1e-12 && w[0] != w[1]));
            assert!((polyline_length(&r) - 40.0).abs() < 1e-9);
        }
        assert_eq!(resample_max_segment(&sq, 3.0).len(), 17); // 4 segments × 4 parts + 1
        assert_eq!(resample_step(&sq, 2.5).len(), 17); // samples at 2.5 mm, corners coincide
    }
}
