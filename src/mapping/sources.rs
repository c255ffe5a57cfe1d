//! Geometric density sources: constant, point source, line source (paper Fig. 3c).
//!
//! Point and line sources share a [`RadialProfile`]: with d the distance (mm) from the point or
//! polyline and t = d / `radius_mm`,
//!
//! ```text
//! ρ(d) = floor + (peak − floor) · w(t)   for d < radius_mm
//! ρ(d) = floor                           for d ≥ radius_mm
//! ```
//!
//! where the [`Falloff`] w: [0, 1] → [0, 1] has w(0) = 1 and w(1) = 0, so ρ is continuous at the
//! radius. `peak < floor` is allowed (a source that removes material).

use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::mapping::DensityMap;
use crate::shape::closest_on_segment;
use glam::DVec2;

/// σ of the [`Falloff::Gaussian`] profile is `radius_mm / GAUSSIAN_SIGMAS_PER_RADIUS`.
pub const GAUSSIAN_SIGMAS_PER_RADIUS: f64 = 3.0;

/// Shape of the transition from `peak` (t = 0) to `floor` (t = 1), t = distance / radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Falloff {
    /// w(t) = 1 − t.
    Linear,
    /// w(t) = 1 − (3t² − 2t³): zero slope at the centre and at the radius.
    #[default]
    Smoothstep,
    /// Truncated Gaussian with σ = radius / 3 ([`GAUSSIAN_SIGMAS_PER_RADIUS`]), shifted and
    /// rescaled so that w(1) = 0 exactly: w(t) = (e^(−k²t²/2) − e^(−k²/2)) / (1 − e^(−k²/2)), k = 3.
    /// (w(½) ≈ 0.31706.)
    Gaussian,
}

impl Falloff {
    /// w(t) for t in [0, 1]; t is clamped to that range (NaN reads as 1, i.e. w = 0).
    pub fn weight(self, t: f64) -> f64 {
        let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
        match self {
            Falloff::Linear => 1.0 - t,
            Falloff::Smoothstep => 1.0 - t * t * (3.0 - 2.0 * t),
            Falloff::Gaussian => {
                let k2 = GAUSSIAN_SIGMAS_PER_RADIUS * GAUSSIAN_SIGMAS_PER_RADIUS;
                let tail = (-0.5 * k2).exp();
                (((-0.5 * k2 * t * t).exp() - tail) / (1.0 - tail)).clamp(0.0, 1.0)
            }
        }
    }
}

/// Distance profile of a point or line source. Build with [`RadialProfile::new`] and the
/// `with_*` methods; validated when a source is constructed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialProfile {
    /// Radius of influence, mm (> 0).
    pub radius_mm: f64,
    /// ρ at distance 0, in [0, 1].
    pub peak: f64,
    /// ρ at and beyond the radius, in [0, 1].
    pub floor: f64,
    pub falloff: Falloff,
}

impl Default for RadialProfile {
    /// radius 10 mm, peak 1, floor 0, smoothstep.
    fn default() -> Self {
        RadialProfile { radius_mm: 10.0, peak: 1.0, floor: 0.0, falloff: Falloff::Smoothstep }
    }
}

impl RadialProfile {
    /// Default profile (peak 1, floor 0, smoothstep) with the given radius (mm).
    pub fn new(radius_mm: f64) -> Self {
        RadialProfile { radius_mm, ..Default::default() }
    }
    pub fn with_peak(mut self, peak: f64) -> Self {
        self.peak = peak;
        self
    }
    pub fn with_floor(mut self, floor: f64) -> Self {
        self.floor = floor;
        self
    }
    pub fn with_falloff(mut self, falloff: Falloff) -> Self {
        self.falloff = falloff;
        self
    }
    /// Checks radius > 0 and peak, floor in [0, 1] (all finite).
    pub fn validate(&self) -> Result<()> {
        check_positive("radius_mm", self.radius_mm)?;
        check_range("peak", self.peak, 0.0, 1.0)?;
        check_range("floor", self.floor, 0.0, 1.0)?;
        Ok(())
    }
    /// ρ at distance `d` (mm) from the source; `floor` for d ≥ radius or NaN.
    pub fn at_distance(&self, d: f64) -> f64 {
        if d.is_nan() || d >= self.radius_mm {
            return self.floor;
        }
        let w = self.falloff.weight(d.max(0.0) / self.radius_mm);
        (self.floor + (self.peak - self.floor) * w).clamp(0.0, 1.0)
    }
}

/// ρ = `value` everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantSource {
    value: f64,
}

impl ConstantSource {
    /// `value` in [0, 1].
    pub fn new(value: f64) -> Result<Self> {
        Ok(ConstantSource { value: check_range("value", value, 0.0, 1.0)? })
    }
    pub fn value(&self) -> f64 {
        self.value
    }
}

impl DensityMap for ConstantSource {
    fn density(&self, _p: DVec2) -> f64 {
        self.value
    }
}

/// Radial falloff around one centre point: ρ(p) = profile(|p − center|).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSource {
    center: DVec2,
    profile: RadialProfile,
}

impl PointSource {
    /// `center` in mm (finite); `profile` validated by [`RadialProfile::validate`].
    pub fn new(center: DVec2, profile: RadialProfile) -> Result<Self> {
        check_finite("center.x", center.x)?;
        check_finite("center.y", center.y)?;
        profile.validate()?;
        Ok(PointSource { center, profile })
    }
    pub fn center(&self) -> DVec2 {
        self.center
    }
    pub fn profile(&self) -> RadialProfile {
        self.profile
    }
}

impl DensityMap for PointSource {
    fn density(&self, p: DVec2) -> f64 {
        self.profile.at_distance(p.distance(self.center))
    }
}

/// Falloff with the distance to an open polyline: ρ(p) = profile(min over segments of the
/// distance from p to the segment), so segment interiors use the perpendicular distance and
/// the ends are rounded caps.
#[derive(Debug, Clone, PartialEq)]
pub struct LineSource {
    points: Vec<DVec2>,
    profile: RadialProfile,
    /// Bounding box of the points grown by the radius: outside it ρ = floor.
    reach_min: DVec2,
    reach_max: DVec2,
    /// Segments near each cell, for polylines with many segments.
    grid: Option<SegmentGrid>,
}

impl LineSource {
    /// `points`: polyline vertices in mm, at least 2 distinct points, all finite. Consecutive
    /// duplicates are dropped. `profile` validated by [`RadialProfile::validate`].
    pub fn new(points: &[DVec2], profile: RadialProfile) -> Result<Self> {
        profile.validate()?;
        let mut pts: Vec<DVec2> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            check_finite(format_args!("points[{i}].x"), p.x)?;
            check_finite(format_args!("points[{i}].y"), p.y)?;
            if pts.last() != Some(p) {
                pts.push(*p);
            }
        }
        if pts.len() < 2 {
            return Err(Error::invalid("points", format!("a line source needs at least 2 distinct points, got {}", pts.len())));
        }
        let r = DVec2::splat(profile.radius_mm);
        let lo = pts.iter().fold(pts[0], |a, p| a.min(*p)) - r;
        let hi = pts.iter().fold(pts[0], |a, p| a.max(*p)) + r;
        let grid = (pts.len() > SEGMENT_GRID_MIN).then(|| SegmentGrid::build(&pts, lo, hi, profile.radius_mm));
        Ok(LineSource { points: pts, profile, reach_min: lo, reach_max: hi, grid })
    }
    /// The polyline without consecutive duplicates, mm.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }
    pub fn profile(&self) -> RadialProfile {
        self.profile
    }
    /// Distance from `p` to the polyline, mm.
    pub fn distance(&self, p: DVec2) -> f64 {
        self.points.windows(2).map(|s| closest_on_segment(s[0], s[1], p).distance(p)).fold(f64::INFINITY, f64::min)
    }
}

impl DensityMap for LineSource {
    fn density(&self, p: DVec2) -> f64 {
        if !(p.cmpge(self.reach_min).all() && p.cmple(self.reach_max).all()) {
            return self.profile.floor;
        }
        let d = match &self.grid {
            Some(g) => g.distance_within(&self.points, p),
            None => self.distance(p),
        };
        self.profile.at_distance(d)
    }
}

/// Polylines with more points than this get a [`SegmentGrid`].
const SEGMENT_GRID_MIN: usize = 16;
/// Most cells of a [`SegmentGrid`].
const SEGMENT_GRID_MAX_CELLS: usize = 1 << 16;

/// Uniform grid over the reach box; each cell lists the segments that can lie within the radius
/// of some point of the cell (distance from the cell centre ≤ radius + half the cell diagonal).
#[derive(Debug, Clone, PartialEq)]
struct SegmentGrid {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// CSR: segments of cell c are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl SegmentGrid {
    fn build(pts: &[DVec2], lo: DVec2, hi: DVec2, radius: f64) -> SegmentGrid {
        let size = hi - lo;
        let max_cells = (4 * pts.len()).clamp(64, SEGMENT_GRID_MAX_CELLS) as f64;
        let mut cell = radius.max((size.x * size.y / max_cells).sqrt());
        // Very elongated boxes: grow the cell until the grid fits (the cells must cover the box).
        let count = |cell: f64| ((size.x / cell).ceil().max(1.0), (size.y / cell).ceil().max(1.0));
        while count(cell).0 * count(cell).1 > SEGMENT_GRID_MAX_CELLS as f64 {
            cell *= 1.5;
        }
        let (nx, ny) = (count(cell).0 as usize, count(cell).1 as usize);
        let reach = radius + cell * std::f64::consts::FRAC_1_SQRT_2;
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let to_cell = |v: f64, o: f64, n: usize| (((v - o) / cell).floor().max(0.0) as usize).min(n - 1);
        for (k, s) in pts.windows(2).enumerate() {
            let (a, b) = (s[0].min(s[1]) - DVec2::splat(radius), s[0].max(s[1]) + DVec2::splat(radius));
            for cy in to_cell(a.y, lo.y, ny)..=to_cell(b.y, lo.y, ny) {
                for cx in to_cell(a.x, lo.x, nx)..=to_cell(b.x, lo.x, nx) {
                    let c = lo + DVec2::new((cx as f64 + 0.5) * cell, (cy as f64 + 0.5) * cell);
                    if closest_on_segment(s[0], s[1], c).distance(c) <= reach {
                        pairs.push(((cy * nx + cx) as u32, k as u32));
                    }
                }
            }
        }
        pairs.sort_unstable();
        let mut start = vec![0u32; nx * ny + 1];
        for &(c, _) in &pairs {
            start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        SegmentGrid { origin: lo, cell, nx, ny, start, items: pairs.into_iter().map(|(_, k)| k).collect() }
    }

    /// Distance to the polyline if it is below the radius; otherwise some value ≥ the radius
    /// (∞ when no segment is near). `p` must be finite.
    fn distance_within(&self, pts: &[DVec2], p: DVec2) -> f64 {
        let cx = (((p.x - self.origin.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let cy = (((p.y - self.origin.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        let c = cy * self.nx + cx;
        self.items[self.start[c] as usize..self.start[c + 1] as usize]
            .iter()
            .map(|&k| closest_on_segment(pts[k as usize], pts[k as usize + 1], p).distance(p))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn falloff_closed_forms() {
        let g = |t: f64| ((-4.5 * t * t).exp() - (-4.5f64).exp()) / (1.0 - (-4.5f64).exp());
        for (f, half) in [(Falloff::Linear, 0.5), (Falloff::Smoothstep, 0.5), (Falloff::Gaussian, g(0.5))] {
            assert!(close(f.weight(0.0), 1.0), "{f:?} at 0");
            assert!(close(f.weight(0.5), half), "{f:?} at 1/2");
            assert!(close(f.weight(1.0), 0.0), "{f:?} at 1");
        }
        assert!((Falloff::Gaussian.weight(0.5) - 0.31706).abs() < 1e-5);
        assert!(close(Falloff::Smoothstep.weight(0.25), 1.0 - (3.0 * 0.0625 - 2.0 * 0.015625)));
        assert!(close(Falloff::Linear.weight(0.25), 0.75));
        assert_eq!(Falloff::Linear.weight(f64::NAN), 0.0);
    }

    #[test]
    fn point_source_values() {
        let c = v(5.0, -2.0);
        for falloff in [Falloff::Linear, Falloff::Smoothstep, Falloff::Gaussian] {
            let s = PointSource::new(c, RadialProfile::new(4.0).with_peak(0.9).with_floor(0.1).with_falloff(falloff)).unwrap();
            assert!(close(s.density(c), 0.9));
            let half = 0.1 + 0.8 * falloff.weight(0.5);
            assert!(close(s.density(c + v(2.0, 0.0)), half));
            assert!(close(s.density(c + v(0.0, -2.0)), half), "radial symmetry");
            assert!(close(s.density(c + v(4.0, 0.0)), 0.1), "at the radius");
            assert!(close(s.density(c + v(3.0, 4.0)), 0.1), "beyond the radius");
            assert!(close(s.density(c + v(300.0, 4.0)), 0.1));
            assert_eq!(s.density(v(f64::NAN, 0.0)), 0.1);
        }
        // Linear at 1 mm of 4: 0.1 + 0.8 * 0.75.
        let s = PointSource::new(c, RadialProfile::new(4.0).with_peak(0.9).with_floor(0.1).with_falloff(Falloff::Linear)).unwrap();
        assert!(close(s.density(c + v(0.6, 0.8)), 0.7));
        // Inverted source: peak below floor.
        let s = PointSource::new(c, RadialProfile::new(2.0).with_peak(0.0).with_floor(1.0).with_falloff(Falloff::Linear)).unwrap();
        assert!(close(s.density(c + v(1.0, 0.0)), 0.5));
        assert!(close(s.density(c), 0.0));
    }

    #[test]
    fn line_source_distances() {
        let l =
            LineSource::new(&[v(0.0, 0.0), v(10.0, 0.0), v(10.0, 10.0)], RadialProfile::new(4.0).with_falloff(Falloff::Linear)).unwrap();
        assert!(close(l.distance(v(5.0, 3.0)), 3.0), "interior of first segment");
        assert!(close(l.distance(v(13.0, 5.0)), 3.0), "interior of second segment");
        assert!(close(l.distance(v(-3.0, -4.0)), 5.0), "beyond the start point");
        assert!(close(l.distance(v(10.0, 12.0)), 2.0), "beyond the end point");
        assert!(close(l.distance(v(12.0, -1.0)), 5f64.sqrt()), "outside the corner");
        assert!(close(l.density(v(5.0, 3.0)), 0.25));
        assert!(close(l.density(v(5.0, -1.0)), 0.75));
        assert!(close(l.density(v(5.0, 0.0)), 1.0));
        assert!(close(l.density(v(10.0, 12.0)), 0.5));
        assert!(close(l.density(v(-1.2, -1.6)), 0.5), "round cap at the start");
        assert_eq!(l.density(v(5.0, 4.0)), 0.0, "at the radius");
        assert_eq!(l.density(v(100.0, 4.0)), 0.0, "far away");
        assert_eq!(l.density(v(f64::NAN, 4.0)), 0.0);
        // Smoothstep and floor.
        let l = LineSource::new(&[v(0.0, 0.0), v(0.0, 0.0), v(0.0, 8.0)], RadialProfile::new(2.0).with_floor(0.2)).unwrap();
        assert_eq!(l.points().len(), 2);
        assert!(close(l.density(v(1.0, 4.0)), 0.2 + 0.8 * 0.5));
        assert!(close(l.density(v(-0.5, 4.0)), 0.2 + 0.8 * Falloff::Smoothstep.weight(0.25)));
        assert!(close(l.density(v(3.0, 4.0)), 0.2));
    }

    #[test]
    fn long_polyline_grid_matches_brute_force() {
        // A 400-point zig-zag spiral with a small radius exercises the segment grid.
        let pts: Vec<DVec2> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.05;
                let r = 5.0 + 2.0 * t + if i % 2 == 0 { 0.7 } else { -0.7 };
                v(r * t.cos(), r * t.sin())
            })
            .collect();
        for radius in [0.4, 3.0, 60.0] {
            let l = LineSource::new(&pts, RadialProfile::new(radius).with_falloff(Falloff::Linear).with_floor(0.1)).unwrap();
            assert!(l.grid.is_some());
            let mut state = 99u64;
            let mut near = 0;
            for _ in 0..4000 {
                let mut next = || {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    ((state >> 11) as f64 / (1u64 << 53) as f64) * 100.0 - 50.0
                };
                let p = v(next(), next());
                let want = l.profile().at_distance(l.distance(p));
                near += (want > 0.1) as usize;
                assert!((l.density(p) - want).abs() < 1e-12, "radius {radius} at {p}");
            }
            assert!(near > 50, "radius {radius}: only {near} samples near the line");
        }
    }

    #[test]
    fn elongated_polyline_grid_covers_its_box() {
        // 1 m long, 10 nm radius: aspect 5e7, so the grid must grow its cells (the loop in
        // `SegmentGrid::build`) rather than leave the far end uncovered.
        let pts: Vec<DVec2> = (0..=40).map(|i| v(i as f64 * 25.0, 0.0)).collect();
        let r = 1e-5;
        let l = LineSource::new(&pts, RadialProfile::new(r).with_falloff(Falloff::Linear)).unwrap();
        let g = l.grid.as_ref().unwrap();
        assert!(g.nx * g.ny <= SEGMENT_GRID_MAX_CELLS);
        assert!(g.cell > ((1000.0 + 2.0 * r) * 2.0 * r / 164.0f64).sqrt(), "the cell grew");
        assert!((l.density(v(999.0, 1e-6)) - 0.9).abs() < 1e-6);
        assert!((l.density(v(0.5, -5e-6)) - 0.5).abs() < 1e-6);
        assert_eq!(l.density(v(500.0, 2e-5)), 0.0);
    }

    #[test]
    fn constructors_reject_bad_input() {
        let msg = |r: Result<PointSource>| r.unwrap_err().to_string();
        assert!(msg(PointSource::new(v(f64::NAN, 0.0), RadialProfile::default())).contains("center.x"));
        assert!(msg(PointSource::new(v(0.0, f64::INFINITY), RadialProfile::default())).contains("center.y"));
        assert!(msg(PointSource::new(v(0.0, 0.0), RadialProfile::new(0.0))).contains("radius_mm"));
        assert!(msg(PointSource::new(v(0.0, 0.0), RadialProfile::new(-1.0))).contains("-1"));
        assert!(msg(PointSource::new(v(0.0, 0.0), RadialProfile::new(f64::NAN))).contains("not finite"));
        assert!(msg(PointSource::new(v(0.0, 0.0), RadialProfile::new(1.0).with_peak(1.5))).contains("peak"));
        assert!(msg(PointSource::new(v(0.0, 0.0), RadialProfile::new(1.0).with_floor(-0.1))).contains("floor"));
        let e = LineSource::new(&[v(1.0, 1.0)], RadialProfile::default()).unwrap_err();
        assert!(matches!(e, Error::InvalidArgument { ref argument, .. } if argument == "points"), "{e}");
        assert!(LineSource::new(&[v(1.0, 1.0), v(1.0, 1.0)], RadialProfile::default()).unwrap_err().to_string().contains("got 1"));
        assert!(LineSource::new(&[v(1.0, 1.0), v(2.0, f64::NAN)], RadialProfile::default())
            .unwrap_err()
            .to_string()
            .contains("points[1].y"));
        assert!(LineSource::new(&[], RadialProfile::default()).is_err());
        assert!(ConstantSource::new(1.01).unwrap_err().to_string().contains("value"));
        assert!(ConstantSource::new(f64::NAN).is_err());
        assert_eq!(ConstantSource::new(0.25).unwrap().density(v(1e6, -3.0)), 0.25);
    }
}
