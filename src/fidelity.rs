//! Fidelity of a toolpath to its material-density target (docs/pipeline.md §8, primary measure).
//!
//! The path is clipped into square cells of a given size; in each cell fully inside the shape,
//! the measured length density (path length in the cell / cell area, 1/mm) is compared with the
//! cell mean of the target L(x). Reported per cell size: relative L1 error
//! Σ|measured − target| / Σ target, the largest absolute error, and Pearson's r.

use crate::error::{check_finite_points, check_positive, Error, Result};
use crate::shape::TargetShape;
use glam::DVec2;

/// Most cells one fidelity grid may hold.
pub const MAX_FIDELITY_CELLS: usize = 1 << 24;
/// Sub-samples per cell side for the target mean and the "fully inside" test.
const SUBSAMPLES: usize = 8;

/// Agreement of a path with its target at one cell size.
#[derive(Debug, Clone, PartialEq)]
pub struct Fidelity {
    /// Cell side, mm.
    pub cell_mm: f64,
    /// Cells compared (those fully inside the shape); 0 when none is, and the metrics are NaN.
    pub cells: usize,
    /// Σ|measured − target| / Σ target over the compared cells.
    pub relative_l1: f64,
    /// max |measured − target|, 1/mm.
    pub max_abs_error: f64,
    /// Pearson correlation of measured and target cell values (NaN when either is constant).
    pub pearson_r: f64,
    /// Path length falling in the compared cells, mm.
    pub compared_length_mm: f64,
}

/// Measures `segments` (polylines, mm) against the target length density `target` (1/mm) at
/// each of `cell_sizes_mm` over the shape's bounding box, anchored at its min corner.
///
/// A cell size that leaves no cell fully inside the shape gives `cells == 0` and NaN metrics.
/// Errors: non-positive or non-finite cell size; more than [`MAX_FIDELITY_CELLS`] cells; a
/// non-finite point (`NonFinite` naming `segments[i][j]`) or target value (naming `target`).
pub fn fidelity(
    shape: &TargetShape,
    segments: &[Vec<DVec2>],
    target: &dyn Fn(DVec2) -> f64,
    cell_sizes_mm: &[f64],
) -> Result<Vec<Fidelity>> {
    for (i, poly) in segments.iter().enumerate() {
        check_finite_points(format_args!("segments[{i}]"), poly)?;
    }
    cell_sizes_mm.iter().map(|&c| fidelity_at(shape, segments, target, c)).collect()
}

fn fidelity_at(shape: &TargetShape, segments: &[Vec<DVec2>], target: &dyn Fn(DVec2) -> f64, cell_mm: f64) -> Result<Fidelity> {
    check_positive("cell_mm", cell_mm)?;
    let b = shape.bbox();
    let nx = (b.size().x / cell_mm).ceil().max(1.0);
    let ny = (b.size().y / cell_mm).ceil().max(1.0);
    if nx * ny > MAX_FIDELITY_CELLS as f64 {
        return Err(Error::out_of_range("cells (bbox / cell_mm)²", nx * ny, 1.0, MAX_FIDELITY_CELLS as f64));
    }
    let (nx, ny) = (nx as usize, ny as usize);
    let mut length = vec![0.0f64; nx * ny];
    for poly in segments {
        for w in poly.windows(2) {
            accumulate_segment(w[0] - b.min, w[1] - b.min, cell_mm, nx, ny, &mut length);
        }
    }
    let area = cell_mm * cell_mm;
    let (mut measured, mut wanted, mut compared_length) = (Vec::new(), Vec::new(), 0.0);
    for iy in 0..ny {
        for ix in 0..nx {
            let corner = b.min + DVec2::new(ix as f64, iy as f64) * cell_mm;
            let mut sum = 0.0;
            let mut inside = true;
            // Sub-cell centres: a midpoint-rule mean of the target, and an inside test that a
            // cell sharing an edge with the boundary passes.
            'cell: for sy in 0..SUBSAMPLES {
                for sx in 0..SUBSAMPLES {
                    let p = corner + (DVec2::new(sx as f64, sy as f64) + 0.5) * (cell_mm / SUBSAMPLES as f64);
                    if !shape.contains(p) {
                        inside = false;
                        break 'cell;
                    }
                    let t = target(p);
                    if !t.is_finite() {
                        return Err(Error::NonFinite { argument: format!("target at ({}, {})", p.x, p.y), value: t });
                    }
                    sum += t;
                }
            }
            if inside {
                measured.push(length[iy * nx + ix] / area);
                wanted.push(sum / (SUBSAMPLES * SUBSAMPLES) as f64);
                compared_length += length[iy * nx + ix];
            }
        }
    }
    if measured.is_empty() {
        // A shape thinner than the cell (a 9 mm strip at 10 mm cells) has nothing to compare:
        // that is a fact about the measurement, not a failure of the pattern.
        return Ok(Fidelity {
            cell_mm,
            cells: 0,
            relative_l1: f64::NAN,
            max_abs_error: f64::NAN,
            pearson_r: f64::NAN,
            compared_length_mm: 0.0,
        });
    }
    let total_target: f64 = wanted.iter().sum();
    let l1: f64 = measured.iter().zip(&wanted).map(|(m, t)| (m - t).abs()).sum();
    let max_abs_error = measured.iter().zip(&wanted).map(|(m, t)| (m - t).abs()).fold(0.0, f64::max);
    Ok(Fidelity {
        cell_mm,
        cells: measured.len(),
        relative_l1: if total_target > 0.0 { l1 / total_target } else { f64::NAN },
        max_abs_error,
        pearson_r: pearson(&measured, &wanted),
        compared_length_mm: compared_length,
    })
}

/// Adds the length of segment a–b (coordinates relative to the grid origin) to each cell it
/// crosses, by splitting it at every grid line of the `nx` × `ny` grid it crosses (lines
/// outside the grid are skipped: the pieces beyond them fall in no cell, and a segment far
/// longer than the grid would otherwise be split at every one of its lines).
fn accumulate_segment(a: DVec2, b: DVec2, cell: f64, nx: usize, ny: usize, length: &mut [f64]) {
    let d = b - a;
    let len = d.length();
    if len == 0.0 || !len.is_finite() {
        return;
    }
    let mut ts = vec![0.0, 1.0];
    for (lo, hi, delta, lines) in [(a.x, b.x, d.x, nx), (a.y, b.y, d.y, ny)] {
        if delta != 0.0 {
            let (k0, k1) = ((lo.min(hi) / cell).ceil().max(0.0) as i64, (lo.max(hi) / cell).floor().min(lines as f64) as i64);
            for k in k0..=k1 {
                let t = (k as f64 * cell - lo) / delta;
                if t > 0.0 && t < 1.0 {
                    ts.push(t);
                }
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    for w in ts.windows(2) {
        let mid = a + d * (0.5 * (w[0] + w[1]));
        let (ix, iy) = ((mid.x / cell).floor(), (mid.y / cell).floor());
        if ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < ny {
            length[iy as usize * nx + ix as usize] += len * (w[1] - w[0]);
        }
    }
}

/// Pearson's correlation coefficient; NaN when either series has zero variance.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        f64::NAN
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{grid_sample, GridOptions};

    #[test]
    fn a_uniform_grid_matches_its_analytic_density() {
        // Lines at cell centres, spacing 2 mm in both directions: L = 2/s = 1 per mm inside.
        let g = grid_sample(DVec2::ZERO, 100.0, 100.0, &GridOptions::default().with_spacing(2.0).with_bounding_box(false)).unwrap();
        let shape = TargetShape::square(100.0).unwrap();
        let r = fidelity(&shape, &g.polylines, &|_| 1.0, &[10.0, 20.0]).unwrap();
        for f in &r {
            // Interior cells hold exactly 5 lines each way of length 10 (connectors run along the
            // edge cells): only edge cells differ.
            assert_eq!(f.cells, (100.0 / f.cell_mm) as usize * (100.0 / f.cell_mm) as usize);
            assert!(f.relative_l1 < 0.05, "{f:?}");
        }
        let interior = fidelity(&TargetShape::rectangle(DVec2::splat(10.0), 80.0, 80.0).unwrap(), &g.polylines, &|_| 1.0, &[10.0]).unwrap();
        assert!(interior[0].relative_l1 < 1e-12 && interior[0].max_abs_error < 1e-12, "{:?}", interior[0]);
    }

    /// A line far longer than the grid measures the same as its part over the grid (and is
    /// split only at the grid's own lines); non-finite points and targets are errors.
    #[test]
    fn long_segments_are_clipped_and_non_finite_input_is_an_error() {
        let shape = TargetShape::square(100.0).unwrap();
        let lines = |x0: f64, x1: f64| -> Vec<Vec<DVec2>> {
            (0..50).map(|k| vec![DVec2::new(x0, 1.0 + 2.0 * k as f64), DVec2::new(x1, 1.0 + 2.0 * k as f64)]).collect()
        };
        let clipped = fidelity(&shape, &lines(0.0, 100.0), &|_| 0.5, &[10.0]).unwrap();
        // 2·10⁸ grid lines per segment beyond the grid: unclipped, 2·10⁸ split points each.
        let long = fidelity(&shape, &lines(-1e9, 1e9), &|_| 0.5, &[10.0]).unwrap();
        assert_eq!(clipped[0].cells, 100);
        assert!(clipped[0].relative_l1 < 1e-12, "{:?}", clipped[0]);
        // Equal up to the rounding of t on a 2·10⁹ mm segment (~1e-7 relative).
        assert!((long[0].compared_length_mm - clipped[0].compared_length_mm).abs() < 1e-3, "{long:?} {clipped:?}");
        assert!(long[0].relative_l1 < 1e-6, "{long:?}");
        let mut bad = lines(0.0, 100.0);
        bad[3][1].x = f64::NAN;
        match fidelity(&shape, &bad, &|_| 0.5, &[10.0]) {
            Err(Error::NonFinite { argument, .. }) => assert_eq!(argument, "segments[3][1]"),
            other => panic!("{other:?}"),
        }
        match fidelity(&shape, &lines(0.0, 100.0), &|p| if p.x > 50.0 { f64::INFINITY } else { 0.5 }, &[10.0]) {
            Err(Error::NonFinite { argument, .. }) => assert!(argument.starts_with("target"), "{argument}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn graded_lines_correlate_and_a_wrong_target_does_not() {
        // Vertical lines whose spacing halves from left to right: measured density rises with x.
        let mut lines = Vec::new();
        let mut x = 0.25;
        while x < 100.0 {
            lines.push(vec![DVec2::new(x, 0.0), DVec2::new(x, 100.0)]);
            x += 4.0 - 3.0 * x / 100.0;
        }
        let shape = TargetShape::square(100.0).unwrap();
        let target = |p: DVec2| 1.0 / (4.0 - 3.0 * p.x / 100.0);
        let good = &fidelity(&shape, &lines, &target, &[20.0]).unwrap()[0];
        assert!(good.pearson_r > 0.95, "{good:?}");
        let reversed = |p: DVec2| 1.0 / (1.0 + 3.0 * p.x / 100.0);
        let bad = &fidelity(&shape, &lines, &reversed, &[20.0]).unwrap()[0];
        assert!(bad.pearson_r < -0.7, "{bad:?}");
        assert!(bad.relative_l1 > good.relative_l1 * 3.0);
    }

    #[test]
    fn a_shape_thinner_than_the_cell_compares_nothing() {
        let strip = TargetShape::rectangle(DVec2::ZERO, 150.0, 9.0).unwrap();
        let line = vec![vec![DVec2::new(0.0, 4.5), DVec2::new(150.0, 4.5)]];
        let r = fidelity(&strip, &line, &|_| 1.0, &[10.0, 3.0]).unwrap();
        assert_eq!(r[0].cells, 0);
        assert!(r[0].relative_l1.is_nan() && r[0].pearson_r.is_nan() && r[0].compared_length_mm == 0.0);
        assert!(r[1].cells > 0 && r[1].relative_l1.is_finite());
    }

    #[test]
    fn segments_split_exactly_across_cells() {
        let mut length = vec![0.0; 9];
        accumulate_segment(DVec2::new(0.5, 0.5), DVec2::new(2.5, 2.5), 1.0, 3, 3, &mut length);
        let diag = 2.0f64.sqrt();
        assert!((length[0] - diag / 2.0).abs() < 1e-12 && (length[4] - diag).abs() < 1e-12 && (length[8] - diag / 2.0).abs() < 1e-12);
        assert!((length.iter().sum::<f64>() - 2.0 * diag).abs() < 1e-12);
    }

    #[test]
    fn bad_cells_are_errors() {
        let shape = TargetShape::square(10.0).unwrap();
        assert!(fidelity(&shape, &[], &|_| 1.0, &[0.0]).unwrap_err().to_string().contains("cell_mm"));
        assert!(fidelity(&shape, &[], &|_| 1.0, &[f64::NAN]).is_err());
        assert_eq!(fidelity(&shape, &[], &|_| 1.0, &[20.0]).unwrap()[0].cells, 0, "a cell larger than the shape compares nothing");
        assert!(fidelity(&shape, &[], &|_| 1.0, &[1e-5]).is_err());
    }
}
