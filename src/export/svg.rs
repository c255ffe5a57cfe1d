//! SVG preview of a toolpath (mm, +y up), built with [`crate::io::Svg`].
//!
//! Groups: `shape` (optional outline), then per layer `layer-{i}` holding `layer-{i}-pattern`,
//! `layer-{i}-pass`, `layer-{i}-travel` (dashed grey), `layer-{i}-arrows` (optional direction
//! arrows, `<polygon>`s), and finally `start` (optional marker at the first point). Every segment
//! is one `<polyline>`, so a layer group holds exactly as many polylines as the layer has
//! segments (fewer when travel is hidden). Layer colours cycle through [`LAYER_COLORS`] (pattern)
//! and [`PASS_COLORS`] (pass); lower layers are drawn wider so they stay visible under upper ones.

use crate::error::{check_finite, Error, Result};
use crate::io::svg::num;
use crate::io::{Svg, SvgStyle};
use crate::shape::{Aabb, TargetShape};
use crate::toolpath::{SegmentKind, Toolpath};
use glam::DVec2;
use std::path::Path;

/// Pattern colour of layer `i % 8`.
pub const LAYER_COLORS: [&str; 8] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
/// Pass colour of layer `i % 8` (darker shade of the same hue).
pub const PASS_COLORS: [&str; 8] = ["#0d3b5e", "#6b1010", "#155015", "#4a2f66", "#804000", "#0b5f68", "#462b25", "#803c70"];
/// Travel colour.
pub const TRAVEL_COLOR: &str = "#888888";

/// Options for [`toolpath_svg`].
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Stroke of the top layer's extrusion, mm (> 0); default 0.5 (about a bead).
    pub stroke_width_mm: f64,
    /// Draw travel moves (dashed); default true.
    pub show_travel: bool,
    /// Mark the first point with a circle; default true.
    pub start_marker: bool,
    /// A direction arrow every this many mm along each extrusion segment (> 0); default off.
    pub arrow_spacing_mm: Option<f64>,
    /// Margin around the drawing, mm (≥ 0); default 5.
    pub margin_mm: f64,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions { stroke_width_mm: 0.5, show_travel: true, start_marker: true, arrow_spacing_mm: None, margin_mm: 5.0 }
    }
}

impl SvgOptions {
    /// Stroke width, mm.
    pub fn with_stroke_width(mut self, mm: f64) -> Self {
        self.stroke_width_mm = mm;
        self
    }
    /// Show or hide travel moves.
    pub fn with_travel(mut self, on: bool) -> Self {
        self.show_travel = on;
        self
    }
    /// Show or hide the start marker.
    pub fn with_start_marker(mut self, on: bool) -> Self {
        self.start_marker = on;
        self
    }
    /// Direction arrows every `mm` of extrusion.
    pub fn with_arrows(mut self, mm: f64) -> Self {
        self.arrow_spacing_mm = Some(mm);
        self
    }
    /// Checks the numbers; errors name the field.
    pub fn validate(&self) -> Result<()> {
        check_finite("options.stroke_width_mm", self.stroke_width_mm)?;
        if !(self.stroke_width_mm > 0.0) {
            return Err(Error::invalid("options.stroke_width_mm", format!("must be > 0, got {}", self.stroke_width_mm)));
        }
        if let Some(a) = self.arrow_spacing_mm {
            check_finite("options.arrow_spacing_mm", a)?;
            if !(a > 0.0) {
                return Err(Error::invalid("options.arrow_spacing_mm", format!("must be > 0, got {a}")));
            }
        }
        check_finite("options.margin_mm", self.margin_mm)?;
        if self.margin_mm < 0.0 {
            return Err(Error::invalid("options.margin_mm", format!("must be ≥ 0, got {}", self.margin_mm)));
        }
        Ok(())
    }
}

/// The preview document. `shape` adds its outline underneath. Errors: bad options; a toolpath
/// that fails [`Toolpath::validate`].
pub fn toolpath_svg(toolpath: &Toolpath, shape: Option<&TargetShape>, options: &SvgOptions) -> Result<String> {
    options.validate()?;
    toolpath.validate()?;
    let all: Vec<DVec2> = toolpath.layers.iter().flat_map(|l| &l.segments).flat_map(|s| s.points.iter().copied()).collect();
    let mut b = Aabb::from_points(&all).unwrap_or(Aabb { min: DVec2::ZERO, max: DVec2::ONE });
    if let Some(s) = shape {
        b = Aabb { min: b.min.min(s.bbox().min), max: b.max.max(s.bbox().max) };
    }
    let mut svg = Svg::new(b.min, b.max, options.margin_mm);
    if let Some(s) = shape {
        let rings: Vec<&[DVec2]> = (0..s.ring_count()).map(|r| s.ring(r)).collect();
        svg.begin_group("shape", None);
        svg.polygon_with_holes(&rings, Some(&SvgStyle::stroke("#555555", 0.2).with_fill("#f4f4f4")));
        svg.end_group();
    }
    let w = options.stroke_width_mm;
    let n = toolpath.layers.len();
    let mut travel_ids = Vec::new();
    for (li, layer) in toolpath.layers.iter().enumerate() {
        let width = w * (1.0 + 0.6 * (n - 1 - li) as f64 / (n.max(2) - 1) as f64);
        svg.begin_group(&format!("layer-{li}"), None);
        let kinds = [
            (SegmentKind::Pattern, SvgStyle::stroke(LAYER_COLORS[li % 8], width)),
            (SegmentKind::Pass, SvgStyle::stroke(PASS_COLORS[li % 8], width)),
            (SegmentKind::Travel, SvgStyle::stroke(TRAVEL_COLOR, 0.4 * w)),
        ];
        for (kind, style) in kinds {
            if kind == SegmentKind::Travel && !options.show_travel {
                continue;
            }
            let id = format!("layer-{li}-{}", kind.name());
            svg.begin_group(&id, Some(&style));
            for s in layer.segments.iter().filter(|s| s.kind == kind) {
                svg.polyline(&s.points, false, None);
            }
            svg.end_group();
            if kind == SegmentKind::Travel {
                travel_ids.push(id);
            }
        }
        if let Some(spacing) = options.arrow_spacing_mm {
            svg.begin_group(&format!("layer-{li}-arrows"), Some(&SvgStyle::fill(PASS_COLORS[li % 8])));
            for s in layer.segments.iter().filter(|s| s.kind.is_extrusion()) {
                arrows(&mut svg, &s.points, spacing, 3.0 * w);
            }
            svg.end_group();
        }
        svg.end_group();
    }
    if options.start_marker {
        if let Some(p) = toolpath.layers.first().and_then(|l| l.segments.first()).map(|s| s.points[0]) {
            svg.begin_group("start", Some(&SvgStyle::fill("#00a000").with_opacity(0.8)));
            svg.circle(p, 2.0 * w, None);
            svg.end_group();
        }
    }
    let mut doc = svg.finish();
    // The Svg builder has no dash style: add the attribute to the travel groups' opening tags.
    let dash = format!(" stroke-dasharray=\"{} {}\"", num(2.0 * w), num(1.5 * w));
    for id in travel_ids {
        let tag = format!("<g id=\"{id}\"");
        doc = doc.replacen(&tag, &format!("{tag}{dash}"), 1);
    }
    Ok(doc)
}

/// A small triangle pointing along the path every `spacing` mm of arc length (first at spacing/2).
fn arrows(svg: &mut Svg, pts: &[DVec2], spacing: f64, size: f64) {
    let mut next = 0.5 * spacing;
    let mut acc = 0.0;
    for w in pts.windows(2) {
        let len = w[0].distance(w[1]);
        if len <= 0.0 {
            continue;
        }
        let dir = (w[1] - w[0]) / len;
        while next <= acc + len {
            let tip = w[0] + dir * (next - acc + 0.5 * size);
            let base = tip - dir * size;
            let side = dir.perp() * (0.4 * size);
            svg.polyline(&[tip, base + side, base - side], true, None);
            next += spacing;
        }
        acc += len;
    }
}

/// Writes [`toolpath_svg`] to `path`.
pub fn write_toolpath_svg(path: impl AsRef<Path>, toolpath: &Toolpath, shape: Option<&TargetShape>, options: &SvgOptions) -> Result<()> {
    crate::io::write_text(path.as_ref(), &toolpath_svg(toolpath, shape, options)?)
}
