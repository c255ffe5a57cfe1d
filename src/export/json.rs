//! JSON report: every toolpath metric (and per-layer metrics), the options, the tour metrics
//! when given, and caller-supplied extra entries.
//!
//! A tiny deterministic writer ([`JsonValue`]): objects keep insertion order, two-space
//! indentation, `\n` line ends, floats in Rust's shortest round-trip form (`1`, `0.25`,
//! `83.33333333333333`), non-finite floats as `null`. Same input → same bytes.
//!
//! Document shape:
//! ```text
//! { "format": "decayfab-toolpath", "version": 1,
//!   "toolpath": { <every ToolpathMetrics field except per_layer>, "per_layer": [ {..}, .. ] },
//!   "options": { <every ToolpathOptions field> },
//!   "tour": { <every TourMetrics field> },        // only when tour metrics are passed
//!   <extra keys, in the order given> }
//! ```

use crate::error::{Error, Result};
use crate::toolpath::{ExtraPass, LayerMetrics, Toolpath, ToolpathMetrics, ToolpathOptions};
use crate::tour::TourMetrics;
use std::fmt::Write as _;
use std::path::Path;

/// A JSON value. `Object` keeps its entries in order (and may not repeat a key; [`to_json`]
/// checks the top level).
#[derive(Debug, Clone, PartialEq)]
pub enum JsonValue {
    Null,
    Bool(bool),
    Int(i64),
    /// Written in shortest round-trip form; NaN and infinities become `null`.
    Number(f64),
    String(String),
    Array(Vec<JsonValue>),
    Object(Vec<(String, JsonValue)>),
}

impl From<f64> for JsonValue {
    fn from(v: f64) -> Self {
        JsonValue::Number(v)
    }
}
impl From<usize> for JsonValue {
    fn from(v: usize) -> Self {
        JsonValue::Int(v as i64)
    }
}
impl From<bool> for JsonValue {
    fn from(v: bool) -> Self {
        JsonValue::Bool(v)
    }
}
impl From<&str> for JsonValue {
    fn from(v: &str) -> Self {
        JsonValue::String(v.to_string())
    }
}
impl From<String> for JsonValue {
    fn from(v: String) -> Self {
        JsonValue::String(v)
    }
}
impl<T: Into<JsonValue>> From<Option<T>> for JsonValue {
    fn from(v: Option<T>) -> Self {
        v.map_or(JsonValue::Null, Into::into)
    }
}

impl JsonValue {
    /// An object from `(key, value)` pairs.
    pub fn object<K: Into<String>>(entries: impl IntoIterator<Item = (K, JsonValue)>) -> JsonValue {
        JsonValue::Object(entries.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    /// Pretty-printed text (two-space indent, no trailing newline).
    pub fn to_pretty(&self) -> String {
        let mut s = String::new();
        self.write(&mut s, 0);
        s
    }

    fn write(&self, out: &mut String, depth: usize) {
        match self {
            JsonValue::Null => out.push_str("null"),
            JsonValue::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
            JsonValue::Int(i) => {
                let _ = write!(out, "{i}");
            }
            JsonValue::Number(v) => {
                if v.is_finite() {
                    // Display never uses an exponent and never prints `-0` as anything but `-0`.
                    let v = if *v == 0.0 { 0.0 } else { *v };
                    let _ = write!(out, "{v}");
                } else {
                    out.push_str("null");
                }
            }
            JsonValue::String(s) => write_string(out, s),
            JsonValue::Array(items) => {
                if items.is_empty() {
                    out.push_str("[]");
                    return;
                }
                out.push('[');
                for (i, v) in items.iter().enumerate() {
                    out.push_str(if i == 0 { "\n" } else { ",\n" });
                    indent(out, depth + 1);
                    v.write(out, depth + 1);
                }
                out.push('\n');
                indent(out, depth);
                out.push(']');
            }
            JsonValue::Object(entries) => {
                if entries.is_empty() {
                    out.push_str("{}");
                    return;
                }
                out.push('{');
                for (i, (k, v)) in entries.iter().enumerate() {
                    out.push_str(if i == 0 { "\n" } else { ",\n" });
                    indent(out, depth + 1);
                    write_string(out, k);
                    out.push_str(": ");
                    v.write(out, depth + 1);
                }
                out.push('\n');
                indent(out, depth);
                out.push('}');
            }
        }
    }
}

fn indent(out: &mut String, depth: usize) {
    for _ in 0..depth {
        out.push_str("  ");
    }
}

fn write_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// Every field of `m` (the exhaustive destructuring makes a new field a compile error here).
pub fn toolpath_metrics_json(m: &ToolpathMetrics) -> JsonValue {
    let ToolpathMetrics {
        layers,
        pattern_length_mm,
        pass_length_mm,
        travel_length_mm,
        total_extruded_mm,
        extrusion_time_s,
        travel_time_s,
        print_time_s,
        segment_count,
        extrusion_segment_count,
        travel_segment_count,
        point_count,
        input_max_turn_deg,
        max_turn_deg,
        smoothed_corners,
        max_smoothing_deviation_mm,
        max_segment_length_mm,
        per_layer,
    } = m;
    JsonValue::object([
        ("layers", (*layers).into()),
        ("pattern_length_mm", (*pattern_length_mm).into()),
        ("pass_length_mm", (*pass_length_mm).into()),
        ("travel_length_mm", (*travel_length_mm).into()),
        ("total_extruded_mm", (*total_extruded_mm).into()),
        ("extrusion_time_s", (*extrusion_time_s).into()),
        ("travel_time_s", (*travel_time_s).into()),
        ("print_time_s", (*print_time_s).into()),
        ("segment_count", (*segment_count).into()),
        ("extrusion_segment_count", (*extrusion_segment_count).into()),
        ("travel_segment_count", (*travel_segment_count).into()),
        ("point_count", (*point_count).into()),
        ("input_max_turn_deg", (*input_max_turn_deg).into()),
        ("max_turn_deg", (*max_turn_deg).into()),
        ("smoothed_corners", (*smoothed_corners).into()),
        ("max_smoothing_deviation_mm", (*max_smoothing_deviation_mm).into()),
        ("max_segment_length_mm", (*max_segment_length_mm).into()),
        ("per_layer", JsonValue::Array(per_layer.iter().map(layer_metrics_json).collect())),
    ])
}

/// Every field of one layer's metrics.
pub fn layer_metrics_json(m: &LayerMetrics) -> JsonValue {
    let LayerMetrics { z_mm, pattern_length_mm, pass_length_mm, travel_length_mm, extruded_mm, print_time_s, segments, points } = m;
    JsonValue::object([
        ("z_mm", (*z_mm).into()),
        ("pattern_length_mm", (*pattern_length_mm).into()),
        ("pass_length_mm", (*pass_length_mm).into()),
        ("travel_length_mm", (*travel_length_mm).into()),
        ("extruded_mm", (*extruded_mm).into()),
        ("print_time_s", (*print_time_s).into()),
        ("segments", (*segments).into()),
        ("points", (*points).into()),
    ])
}

/// Every field of the options (`extra_pass` as `"none"`, `"bounding_box"`, `"perimeter"` or
/// `"perimeter_with_holes"`; `start_near_mm` as `[x, y]` or null).
pub fn options_json(o: &ToolpathOptions) -> JsonValue {
    let ToolpathOptions {
        layers,
        layer_height_mm,
        nozzle_height_mm,
        alternate_direction,
        extra_pass,
        start_near_mm,
        smoothing_tolerance_mm,
        step_mm,
        max_segment_mm,
        speed_mm_s,
        travel_speed_mm_s,
        pressure_psi,
    } = o;
    let pass = match extra_pass {
        ExtraPass::None => "none",
        ExtraPass::BoundingBox => "bounding_box",
        ExtraPass::Perimeter { holes: false } => "perimeter",
        ExtraPass::Perimeter { holes: true } => "perimeter_with_holes",
    };
    JsonValue::object([
        ("layers", (*layers).into()),
        ("layer_height_mm", (*layer_height_mm).into()),
        ("nozzle_height_mm", (*nozzle_height_mm).into()),
        ("alternate_direction", (*alternate_direction).into()),
        ("extra_pass", pass.into()),
        ("start_near_mm", start_near_mm.map_or(JsonValue::Null, |p| JsonValue::Array(vec![p.x.into(), p.y.into()]))),
        ("smoothing_tolerance_mm", (*smoothing_tolerance_mm).into()),
        ("step_mm", (*step_mm).into()),
        ("max_segment_mm", (*max_segment_mm).into()),
        ("speed_mm_s", (*speed_mm_s).into()),
        ("travel_speed_mm_s", (*travel_speed_mm_s).into()),
        ("pressure_psi", (*pressure_psi).into()),
    ])
}

/// Every field of the tour metrics.
pub fn tour_metrics_json(m: &TourMetrics) -> JsonValue {
    let TourMetrics {
        average_turn_deg,
        max_turn_deg,
        total_turn_deg,
        lower_bound_deg,
        lower_bound_total_deg,
        gap_deg,
        self_crossings,
        jumps,
        components,
        length_mm,
        jump_length_mm,
        edges,
        transitions,
    } = m;
    JsonValue::object([
        ("average_turn_deg", (*average_turn_deg).into()),
        ("max_turn_deg", (*max_turn_deg).into()),
        ("total_turn_deg", (*total_turn_deg).into()),
        ("lower_bound_deg", (*lower_bound_deg).into()),
        ("lower_bound_total_deg", (*lower_bound_total_deg).into()),
        ("gap_deg", (*gap_deg).into()),
        ("self_crossings", (*self_crossings).into()),
        ("jumps", (*jumps).into()),
        ("components", (*components).into()),
        ("length_mm", (*length_mm).into()),
        ("jump_length_mm", (*jump_length_mm).into()),
        ("edges", (*edges).into()),
        ("transitions", (*transitions).into()),
    ])
}

/// Keys of the top level that `extra` may not use.
pub const RESERVED_KEYS: [&str; 5] = ["format", "version", "toolpath", "options", "tour"];

/// The JSON report (see the module documentation), ending with a newline.
/// Errors: an `extra` key that is reserved or repeated (`InvalidArgument` "extra"); a toolpath
/// that fails [`Toolpath::validate`] (the report must describe exactly these layers).
pub fn to_json(toolpath: &Toolpath, tour: Option<&TourMetrics>, extra: &[(&str, JsonValue)]) -> Result<String> {
    toolpath.validate()?;
    let mut top: Vec<(String, JsonValue)> = vec![
        ("format".into(), "decayfab-toolpath".into()),
        ("version".into(), JsonValue::Int(1)),
        ("toolpath".into(), toolpath_metrics_json(&toolpath.metrics)),
        ("options".into(), options_json(&toolpath.options)),
    ];
    if let Some(t) = tour {
        top.push(("tour".into(), tour_metrics_json(t)));
    }
    for (i, (k, v)) in extra.iter().enumerate() {
        if RESERVED_KEYS.contains(k) || extra[..i].iter().any(|(q, _)| q == k) {
            return Err(Error::invalid("extra", format!("key `{k}` is reserved or repeated")));
        }
        top.push((k.to_string(), v.clone()));
    }
    let mut s = JsonValue::Object(top).to_pretty();
    s.push('\n');
    Ok(s)
}

/// Writes [`to_json`] to `path`.
pub fn write_json(path: impl AsRef<Path>, toolpath: &Toolpath, tour: Option<&TourMetrics>, extra: &[(&str, JsonValue)]) -> Result<()> {
    crate::io::write_text(path.as_ref(), &to_json(toolpath, tour, extra)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writer_is_plain_json() {
        let v = JsonValue::object([
            ("a", JsonValue::Number(0.25)),
            ("b", JsonValue::Number(f64::NAN)),
            ("c", JsonValue::Array(vec![JsonValue::Int(-3), "q\"\n".into()])),
            ("d", JsonValue::Object(vec![])),
            ("e", JsonValue::Number(-0.0)),
        ]);
        assert_eq!(
            v.to_pretty(),
            "{\n  \"a\": 0.25,\n  \"b\": null,\n  \"c\": [\n    -3,\n    \"q\\\"\\n\"\n  ],\n  \"d\": {},\n  \"e\": 0\n}"
        );
    }
}
