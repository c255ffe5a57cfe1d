//! One CSV row per toolpath point.
//!
//! Columns: `layer,segment,kind,x_mm,y_mm,z_mm,extrude,cumulative_mm`. `segment` counts all
//! segments from 0 across layers; `kind` is `pattern`, `pass` or `travel`; `extrude` is 1 for
//! points of extrusion segments, 0 for travel; `cumulative_mm` is the xy path length from the
//! first point (travel included). Segments share their end points, so a shared point appears
//! once per segment. Numbers have 6 decimals.

use super::fixed;
use crate::error::Result;
use crate::toolpath::Toolpath;
use std::fmt::Write as _;
use std::path::Path;

/// The CSV header line (without newline).
pub const CSV_HEADER: &str = "layer,segment,kind,x_mm,y_mm,z_mm,extrude,cumulative_mm";

/// The toolpath as CSV text: the header plus `toolpath.point_count()` rows, `\n` line ends.
/// Writes the points as they are ([`write_csv`] validates the toolpath first).
pub fn to_csv(toolpath: &Toolpath) -> String {
    let mut out = String::with_capacity(64 * (toolpath.point_count() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    let mut seg = 0usize;
    let mut cum = 0.0;
    let mut prev = None;
    for (li, layer) in toolpath.layers.iter().enumerate() {
        let z = fixed(layer.z_mm, 6);
        for s in &layer.segments {
            let e = if s.kind.is_extrusion() { 1 } else { 0 };
            for p in &s.points {
                if let Some(q) = prev {
                    cum += p.distance(q);
                }
                prev = Some(*p);
                let _ = writeln!(out, "{li},{seg},{},{},{},{z},{e},{}", s.kind.name(), fixed(p.x, 6), fixed(p.y, 6), fixed(cum, 6));
            }
            seg += 1;
        }
    }
    out
}

/// Writes [`to_csv`] to `path`. Errors: a toolpath that fails [`Toolpath::validate`]; I/O.
pub fn write_csv(path: impl AsRef<Path>, toolpath: &Toolpath) -> Result<()> {
    toolpath.validate()?;
    crate::io::write_text(path.as_ref(), &to_csv(toolpath))
}
