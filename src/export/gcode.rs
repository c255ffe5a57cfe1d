//! G-code for gantry extruders (Marlin/RepRap dialect subset).
//!
//! Layout: a `;` comment header with the metrics and settings, `G21` (mm), `G90` (absolute),
//! the extrusion-off command, then for every segment of every layer, for every one of its
//! points, exactly one `G1 X.. Y.. Z.. F..` line (so G1 lines = toolpath points = CSV rows).
//! The first point of a segment (where the machine already is, or the approach to the start)
//! is sent at the travel feed; the remaining points of an extrusion segment at the print feed
//! `speed_mm_s · 60` mm/min, bracketed by the extrusion-on command after that first point and
//! the extrusion-off command after the last one; travel points at `travel_speed_mm_s · 60`.
//! The pressure is written in the header only (the regulator is set by hand on the paper's
//! pneumatic extruder). Coordinates have `decimals` fixed decimals, feeds one decimal.

use super::fixed;
use crate::error::{Error, Result};
use crate::toolpath::Toolpath;
use std::fmt::Write as _;
use std::path::Path;

/// Options for [`to_gcode`].
#[derive(Debug, Clone, PartialEq)]
pub struct GcodeOptions {
    /// Starts extrusion; default `M106` (a pneumatic valve on the fan output). `M3` for a spindle-style output.
    pub extrude_on: String,
    /// Stops extrusion; default `M107`.
    pub extrude_off: String,
    /// Decimals of X, Y, Z, `0..=9`; default 3 (1 µm).
    pub decimals: usize,
    /// Write the comment header; default true.
    pub header: bool,
}

impl Default for GcodeOptions {
    fn default() -> Self {
        GcodeOptions { extrude_on: "M106".into(), extrude_off: "M107".into(), decimals: 3, header: true }
    }
}

impl GcodeOptions {
    /// Extrusion on/off command lines, e.g. `("M3", "M5")`.
    pub fn with_commands(mut self, on: &str, off: &str) -> Self {
        self.extrude_on = on.into();
        self.extrude_off = off.into();
        self
    }
    /// Coordinate decimals.
    pub fn with_decimals(mut self, d: usize) -> Self {
        self.decimals = d;
        self
    }
    /// With or without the comment header.
    pub fn with_header(mut self, on: bool) -> Self {
        self.header = on;
        self
    }
    /// Commands must be one non-empty line each; decimals at most 9.
    pub fn validate(&self) -> Result<()> {
        for (name, c) in [("options.extrude_on", &self.extrude_on), ("options.extrude_off", &self.extrude_off)] {
            if c.trim().is_empty() || c.contains(['\n', '\r']) {
                return Err(Error::invalid(name, format!("must be one non-empty line, got {c:?}")));
            }
        }
        if self.decimals > 9 {
            return Err(Error::out_of_range("options.decimals", self.decimals as f64, 0.0, 9.0));
        }
        Ok(())
    }
}

/// The toolpath as G-code text (see the module documentation), `\n` line ends.
/// Errors: bad options (`InvalidArgument`/`OutOfRange` naming the field); a toolpath that
/// fails [`Toolpath::validate`] (its fields are public: a non-finite point or a speed that is
/// not positive must not reach a machine).
pub fn to_gcode(toolpath: &Toolpath, options: &GcodeOptions) -> Result<String> {
    options.validate()?;
    toolpath.validate()?;
    let o = &toolpath.options;
    let m = &toolpath.metrics;
    let d = options.decimals;
    let print_f = fixed(o.speed_mm_s * 60.0, 1);
    let travel_f = fixed(o.travel_speed_mm_s * 60.0, 1);
    let mut out = String::with_capacity(48 * (m.point_count + 64));
    if options.header {
        let _ = writeln!(out, "; decayfab toolpath (gantry extruder G-code)");
        let _ = writeln!(
            out,
            "; layers: {}, layer_height_mm: {}, nozzle_height_mm: {}",
            m.layers,
            fixed(o.layer_height_mm, 3),
            fixed(o.nozzle_height_mm, 3)
        );
        let _ = writeln!(
            out,
            "; speed_mm_s: {}, travel_speed_mm_s: {}, pressure_psi: {}",
            fixed(o.speed_mm_s, 3),
            fixed(o.travel_speed_mm_s, 3),
            fixed(o.pressure_psi, 1)
        );
        let _ = writeln!(out, "; pattern_length_mm: {}", fixed(m.pattern_length_mm, 3));
        let _ = writeln!(out, "; pass_length_mm: {}", fixed(m.pass_length_mm, 3));
        let _ = writeln!(out, "; travel_length_mm: {}", fixed(m.travel_length_mm, 3));
        let _ = writeln!(out, "; total_extruded_mm: {}", fixed(m.total_extruded_mm, 3));
        let _ = writeln!(out, "; print_time_s: {}", fixed(m.print_time_s, 3));
        let _ = writeln!(out, "; segments: {}, points: {}, max_turn_deg: {}", m.segment_count, m.point_count, fixed(m.max_turn_deg, 3));
        let _ = writeln!(out, "; extrusion on: {}, off: {}", options.extrude_on, options.extrude_off);
    }
    out.push_str("G21\nG90\n");
    let _ = writeln!(out, "{}", options.extrude_off);
    for (li, layer) in toolpath.layers.iter().enumerate() {
        let z = fixed(layer.z_mm, d);
        let _ = writeln!(out, "; layer {li} z={z}");
        for s in &layer.segments {
            let extrude = s.kind.is_extrusion();
            for (i, p) in s.points.iter().enumerate() {
                let f = if i == 0 || !extrude { &travel_f } else { &print_f };
                let _ = writeln!(out, "G1 X{} Y{} Z{z} F{f}", fixed(p.x, d), fixed(p.y, d));
                if i == 0 && extrude {
                    let _ = writeln!(out, "{}", options.extrude_on);
                }
            }
            if extrude {
                let _ = writeln!(out, "{}", options.extrude_off);
            }
        }
    }
    out.push_str("; end\n");
    Ok(out)
}

/// Writes [`to_gcode`] to `path`.
pub fn write_gcode(path: impl AsRef<Path>, toolpath: &Toolpath, options: &GcodeOptions) -> Result<()> {
    crate::io::write_text(path.as_ref(), &to_gcode(toolpath, options)?)
}
