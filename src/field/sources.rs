//! Analytic and sampled direction-field sources (docs/pipeline.md §4). Every constructor validates
//! its arguments and names the bad one; queries never panic.

use super::{clean_confidence, complex_to_cross, cross_to_complex, DirectionField};
use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::mapping::DensityMap;
use glam::DVec2;
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

fn check_point(argument: &str, p: DVec2) -> Result<DVec2> {
    check_finite(format_args!("{argument}.x"), p.x)?;
    check_finite(format_args!("{argument}.y"), p.y)?;
    Ok(p)
}

/// The same cross everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantField {
    angle_deg: f64,
}

impl ConstantField {
    /// `angle_deg`: degrees counter-clockwise from +x (finite).
    pub fn new(angle_deg: f64) -> Result<Self> {
        check_finite("angle_deg", angle_deg)?;
        Ok(ConstantField { angle_deg })
    }
    /// The angle, degrees.
    pub fn angle_deg(&self) -> f64 {
        self.angle_deg
    }
}

impl DirectionField for ConstantField {
    fn angle_rad(&self, _p: DVec2) -> f64 {
        self.angle_deg.to_radians()
    }
}

/// Points away from `center`: θ = atan2(p − c). At the centre itself θ = 0 with confidence 0.
/// As a cross it equals [`TangentialField`] about the same centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialField {
    center: DVec2,
}

impl RadialField {
    /// `center` in mm (finite).
    pub fn new(center: DVec2) -> Result<Self> {
        Ok(RadialField { center: check_point("center", center)? })
    }
    /// The centre, mm.
    pub fn center(&self) -> DVec2 {
        self.center
    }
}

impl DirectionField for RadialField {
    fn angle_rad(&self, p: DVec2) -> f64 {
        let d = p - self.center;
        if d == DVec2::ZERO {
            0.0
        } else {
            d.y.atan2(d.x)
        }
    }
    fn confidence(&self, p: DVec2) -> f64 {
        if p == self.center {
            0.0
        } else {
            1.0
        }
    }
}

/// Circles around `center` counter-clockwise: θ = atan2(p − c) + 90°. At the centre θ = 90°
/// with confidence 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialField {
    radial: RadialField,
}

impl TangentialField {
    /// `center` in mm (finite).
    pub fn new(center: DVec2) -> Result<Self> {
        Ok(TangentialField { radial: RadialField::new(center)? })
    }
    /// The centre, mm.
    pub fn center(&self) -> DVec2 {
        self.radial.center
    }
}

impl DirectionField for TangentialField {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.radial.angle_rad(p) + FRAC_PI_2
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.radial.confidence(p)
    }
}

/// Tangent to a polyline (open or closed).
///
/// With `blend_mm = 0` the angle is the direction of the nearest segment (ties go to the lower
/// segment index), confidence 1. With `blend_mm > 0` every segment k at distance d_k votes with
/// weight w_k = exp(−((d_k − d_min)/blend_mm)²) for its cross e^{4iφ_k}; the angle is
/// arg(Σ w_k e^{4iφ_k})/4 and the confidence |Σ w_k e^{4iφ_k}| / Σ w_k. The blended field is
/// continuous across the bisectors where the nearest segment changes. Cost O(segments) per query.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineTangent {
    points: Vec<DVec2>,
    closed: bool,
    blend_mm: f64,
    /// (start, direction unit vector, length, angle) per segment.
    segments: Vec<(DVec2, DVec2, f64, f64)>,
}

impl PolylineTangent {
    /// `points`: ≥ 2 finite points (mm), consecutive points distinct; `closed` adds the segment
    /// from the last point back to the first; `blend_mm` ≥ 0 (finite).
    pub fn new(points: &[DVec2], closed: bool, blend_mm: f64) -> Result<Self> {
        check_range("blend_mm", blend_mm, 0.0, f64::MAX)?;
        if points.len() < 2 {
            return Err(Error::invalid("points", format!("needs at least 2 points, got {}", points.len())));
        }
        for (i, p) in points.iter().enumerate() {
            check_point(&format!("points[{i}]"), *p)?;
        }
        let n = points.len();
        let count = if closed && n > 2 { n } else { n - 1 };
        let mut segments = Vec::with_capacity(count);
        for i in 0..count {
            let (a, b) = (points[i], points[(i + 1) % n]);
            let d = b - a;
            let len = d.length();
            if !len.is_finite() || len <= 0.0 {
                return Err(Error::invalid(
                    format!("points[{}]", (i + 1) % n),
                    format!("segment {i} has zero or non-finite length ({len} mm); consecutive points must differ"),
                ));
            }
            segments.push((a, d / len, len, d.y.atan2(d.x)));
        }
        Ok(PolylineTangent { points: points.to_vec(), closed, blend_mm, segments })
    }
    /// The polyline's points, mm.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }
    /// Is the polyline closed?
    pub fn closed(&self) -> bool {
        self.closed
    }
    /// The blend distance, mm.
    pub fn blend_mm(&self) -> f64 {
        self.blend_mm
    }

    fn distances(&self, p: DVec2) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.segments.iter().map(move |&(a, u, len, ang)| {
            let t = (p - a).dot(u).clamp(0.0, len);
            ((a + u * t).distance(p), ang)
        })
    }

    /// (angle, confidence) at p.
    fn eval(&self, p: DVec2) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0);
        for (d, ang) in self.distances(p) {
            if d < best.0 {
                best = (d, ang);
            }
        }
        if !best.0.is_finite() {
            return (0.0, 0.0);
        }
        if self.blend_mm == 0.0 {
            return (best.1, 1.0);
        }
        let (mut z, mut wsum) = (DVec2::ZERO, 0.0);
        for (d, ang) in self.distances(p) {
            let s = (d - best.0) / self.blend_mm;
            let w = (-s * s).exp();
            z += w * cross_to_complex(ang);
            wsum += w;
        }
        let c = z.length() / wsum;
        if c < 1e-12 {
            return (best.1, 0.0);
        }
        (complex_to_cross(z), clean_confidence(c))
    }
}

impl DirectionField for PolylineTangent {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.eval(p).0
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.eval(p).1
    }
}

/// Default central-difference step for [`DensityGradient`], mm.
pub const DEFAULT_GRADIENT_STEP_MM: f64 = 0.5;
/// Default gradient floor for [`DensityGradient`], 1/mm.
pub const DEFAULT_GRADIENT_FLOOR_PER_MM: f64 = 1e-6;

/// Direction of steepest ascent of a density map ρ, by central differences:
/// ∇ρ ≈ ((ρ(x+h, y) − ρ(x−h, y)) / 2h, (ρ(x, y+h) − ρ(x, y−h)) / 2h) with h = `step_mm`.
///
/// Confidence ramps linearly from 0 at |∇ρ| ≤ g₀ to 1 at |∇ρ| ≥ 2·g₀ (g₀ =
/// `gradient_floor_per_mm`); where the confidence is 0 (flat or non-finite ρ) the angle is the
/// fallback, 0 rad (+x).
#[derive(Clone)]
pub struct DensityGradient {
    map: Arc<dyn DensityMap>,
    step_mm: f64,
    gradient_floor_per_mm: f64,
}

impl std::fmt::Debug for DensityGradient {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DensityGradient")
            .field("step_mm", &self.step_mm)
            .field("gradient_floor_per_mm", &self.gradient_floor_per_mm)
            .finish()
    }
}

impl DensityGradient {
    /// Gradient of `map` with step [`DEFAULT_GRADIENT_STEP_MM`] and floor
    /// [`DEFAULT_GRADIENT_FLOOR_PER_MM`].
    pub fn new(map: Arc<dyn DensityMap>) -> Self {
        DensityGradient { map, step_mm: DEFAULT_GRADIENT_STEP_MM, gradient_floor_per_mm: DEFAULT_GRADIENT_FLOOR_PER_MM }
    }
    /// Central-difference step h, mm (> 0, finite).
    pub fn with_step_mm(mut self, step_mm: f64) -> Result<Self> {
        self.step_mm = check_positive("step_mm", step_mm)?;
        Ok(self)
    }
    /// Gradient floor g₀, 1/mm (> 0, finite).
    pub fn with_gradient_floor_per_mm(mut self, gradient_floor_per_mm: f64) -> Result<Self> {
        self.gradient_floor_per_mm = check_positive("gradient_floor_per_mm", gradient_floor_per_mm)?;
        Ok(self)
    }
    /// The step, mm.
    pub fn step_mm(&self) -> f64 {
        self.step_mm
    }
    /// The floor, 1/mm.
    pub fn gradient_floor_per_mm(&self) -> f64 {
        self.gradient_floor_per_mm
    }
    /// The central-difference gradient ∇ρ at `p`, 1/mm (may be non-finite if ρ is).
    pub fn gradient(&self, p: DVec2) -> DVec2 {
        let h = self.step_mm;
        let dx = DVec2::new(h, 0.0);
        let dy = DVec2::new(0.0, h);
        let m = &self.map;
        DVec2::new(m.density(p + dx) - m.density(p - dx), m.density(p + dy) - m.density(p - dy)) / (2.0 * h)
    }
    fn eval(&self, p: DVec2) -> (f64, f64) {
        let g = self.gradient(p);
        let mag = g.length();
        if !mag.is_finite() || mag <= self.gradient_floor_per_mm {
            return (0.0, 0.0);
        }
        let c = ((mag - self.gradient_floor_per_mm) / self.gradient_floor_per_mm).min(1.0);
        (g.y.atan2(g.x), c)
    }
}

impl DirectionField for DensityGradient {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.eval(p).0
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.eval(p).1
    }
}

/// Direction of the isolines of a density map: the [`DensityGradient`] angle + 90° (same step,
/// floor and confidence; fallback angle 90° where flat).
#[derive(Debug, Clone)]
pub struct DensityIsoline {
    gradient: DensityGradient,
}

impl DensityIsoline {
    /// Isolines of the map behind `gradient` (configure step and floor there).
    pub fn new(gradient: DensityGradient) -> Self {
        DensityIsoline { gradient }
    }
    /// The underlying gradient source.
    pub fn gradient(&self) -> &DensityGradient {
        &self.gradient
    }
}

impl DirectionField for DensityIsoline {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.gradient.eval(p).0 + FRAC_PI_2
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.gradient.eval(p).1
    }
}

/// Default inverse-distance power of [`UserSamples`].
pub const DEFAULT_IDW_POWER: f64 = 2.0;

/// Crosses given at sample points, interpolated by inverse-distance weighting (Shepard) of
/// e^{4iθ}: z(p) = Σ w_k e^{4iθ_k}, w_k = 1 / |p − p_k|^power; θ(p) = arg z / 4 and the
/// confidence is |z| / Σ w_k (1 where the samples agree, 0 where their crosses cancel).
/// At a sample point the sample's own angle is returned unchanged (not reduced modulo 90°).
/// Cost O(samples) per query.
#[derive(Debug, Clone, PartialEq)]
pub struct UserSamples {
    points: Vec<DVec2>,
    angles_rad: Vec<f64>,
    power: f64,
}

impl UserSamples {
    /// `points` (mm) and `angles_deg` (degrees) of equal, non-zero length; all finite; no two
    /// points equal. Power [`DEFAULT_IDW_POWER`].
    pub fn new(points: &[DVec2], angles_deg: &[f64]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::invalid("points", "needs at least one sample"));
        }
        if points.len() != angles_deg.len() {
            return Err(Error::invalid(
                "angles_deg",
                format!("has {} values but points has {}; they must match", angles_deg.len(), points.len()),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            check_point(&format!("points[{i}]"), *p)?;
        }
        for (i, a) in angles_deg.iter().enumerate() {
            check_finite(format_args!("angles_deg[{i}]"), *a)?;
        }
        let mut order: Vec<usize> = (0..points.len()).collect();
        order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x).then(points[a].y.total_cmp(&points[b].y)));
        for w in order.windows(2) {
            if points[w[0]] == points[w[1]] {
                let (i, j) = (w[0].min(w[1]), w[0].max(w[1]));
                return Err(Error::invalid(format!("points[{j}]"), format!("duplicates points[{i}] ({}, {})", points[i].x, points[i].y)));
            }
        }
        Ok(UserSamples {
            points: points.to_vec(),
            angles_rad: angles_deg.iter().map(|a| a.to_radians()).collect(),
            power: DEFAULT_IDW_POWER,
        })
    }
    /// Inverse-distance power (in [0.5, 16]).
    pub fn with_power(mut self, power: f64) -> Result<Self> {
        self.power = check_range("power", power, 0.5, 16.0)?;
        Ok(self)
    }
    /// The sample points, mm.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }
    /// The sample angles, degrees.
    pub fn angles_deg(&self) -> Vec<f64> {
        self.angles_rad.iter().map(|a| a.to_degrees()).collect()
    }
    /// The power.
    pub fn power(&self) -> f64 {
        self.power
    }
    fn eval(&self, p: DVec2) -> (f64, f64) {
        let (mut kmin, mut d2min) = (0, f64::INFINITY);
        for (k, q) in self.points.iter().enumerate() {
            let d2 = q.distance_squared(p);
            if d2 < d2min {
                (kmin, d2min) = (k, d2);
            }
        }
        if d2min == 0.0 {
            return (self.angles_rad[kmin], 1.0);
        }
        if !d2min.is_finite() {
            return (0.0, 0.0);
        }
        // Weights relative to the nearest sample: (d_min / d_k)^power ∈ (0, 1], no overflow.
        let (mut z, mut wsum) = (DVec2::ZERO, 0.0);
        for (q, a) in self.points.iter().zip(&self.angles_rad) {
            let w = (d2min / q.distance_squared(p)).powf(0.5 * self.power);
            z += w * cross_to_complex(*a);
            wsum += w;
        }
        let c = z.length() / wsum;
        if c < 1e-12 {
            return (self.angles_rad[kmin], 0.0);
        }
        (complex_to_cross(z), clean_confidence(c))
    }
}

impl DirectionField for UserSamples {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.eval(p).0
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.eval(p).1
    }
}

/// A symmetric plane stress tensor [[xx, xy], [xy, yy]] (any consistent unit, e.g. MPa).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StressTensor {
    pub xx: f64,
    pub yy: f64,
    pub xy: f64,
}

/// Direction of the first (algebraically larger) principal stress σ1 and the anisotropy
/// confidence: θ = ½ atan2(2σxy, σxx − σyy), c = |σ1 − σ2| / (|σ1| + |σ2|) ∈ [0, 1].
/// Returns (0, 0) for a zero or non-finite tensor; c = 0 also for an isotropic one.
pub fn principal_stress_direction(s: StressTensor) -> (f64, f64) {
    if !(s.xx.is_finite() && s.yy.is_finite() && s.xy.is_finite()) {
        return (0.0, 0.0);
    }
    let mean = 0.5 * (s.xx + s.yy);
    let radius = (0.25 * (s.xx - s.yy) * (s.xx - s.yy) + s.xy * s.xy).sqrt();
    let (s1, s2) = (mean + radius, mean - radius);
    let denom = s1.abs() + s2.abs();
    if !denom.is_finite() || denom <= 0.0 {
        return (0.0, 0.0);
    }
    let theta = 0.5 * (2.0 * s.xy).atan2(s.xx - s.yy);
    (theta, clean_confidence((s1 - s2).abs() / denom))
}

/// Principal-stress directions of a user stress function (for instance sampled from an FE
/// solution): see [`principal_stress_direction`]. The function must be pure and thread-safe;
/// non-finite tensors read as confidence 0.
#[derive(Clone)]
pub struct PrincipalStress {
    stress: Arc<dyn Fn(DVec2) -> StressTensor + Send + Sync>,
}

impl std::fmt::Debug for PrincipalStress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("PrincipalStress { .. }")
    }
}

impl PrincipalStress {
    /// `stress(p)`: the plane stress tensor at `p` (mm).
    pub fn new(stress: Arc<dyn Fn(DVec2) -> StressTensor + Send + Sync>) -> Self {
        PrincipalStress { stress }
    }
}

impl DirectionField for PrincipalStress {
    fn angle_rad(&self, p: DVec2) -> f64 {
        principal_stress_direction((self.stress)(p)).0
    }
    fn confidence(&self, p: DVec2) -> f64 {
        principal_stress_direction((self.stress)(p)).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructors_reject_bad_input() {
        assert!(ConstantField::new(f64::INFINITY).is_err());
        assert!(RadialField::new(DVec2::new(f64::NAN, 0.0)).is_err());
        let e = PolylineTangent::new(&[DVec2::ZERO, DVec2::ZERO], false, 0.0).unwrap_err();
        assert!(e.to_string().contains("points[1]"), "{e}");
        assert!(PolylineTangent::new(&[DVec2::ZERO], false, 0.0).is_err());
        assert!(PolylineTangent::new(&[DVec2::ZERO, DVec2::X], false, -1.0).is_err());
        let e = UserSamples::new(&[DVec2::ZERO, DVec2::X, DVec2::ZERO], &[0.0, 1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("points[2]"), "{e}");
        assert!(UserSamples::new(&[DVec2::ZERO], &[0.0, 1.0]).is_err());
        assert!(UserSamples::new(&[DVec2::ZERO], &[f64::NAN]).is_err());
        assert!(DensityGradient::new(Arc::new(|_p: DVec2| 0.5)).with_step_mm(0.0).is_err());
    }

    #[test]
    fn flat_density_has_zero_confidence_and_fallback() {
        let g = DensityGradient::new(Arc::new(|_p: DVec2| 0.5));
        assert_eq!(g.confidence(DVec2::new(3.0, 4.0)), 0.0);
        assert_eq!(g.angle_rad(DVec2::new(3.0, 4.0)), 0.0);
        let nan = DensityGradient::new(Arc::new(|_p: DVec2| f64::NAN));
        assert_eq!(nan.confidence(DVec2::ZERO), 0.0);
    }

    #[test]
    fn blended_polyline_is_continuous_across_the_bisector() {
        // An L: along +x then +y; the blended field at the bisector mixes 0° and 90°, which are
        // the same cross, so the confidence stays 1.
        let l = PolylineTangent::new(&[DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0)], false, 2.0).unwrap();
        assert!((l.confidence(DVec2::new(8.0, 2.0)) - 1.0).abs() < 1e-12);
        // A V with a 45° turn: crosses at 0° and 45° cancel on the bisector.
        let v = PolylineTangent::new(&[DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(20.0, 10.0)], false, 2.0).unwrap();
        let on_bisector = DVec2::new(10.0, 0.0) + DVec2::new(-(22.5f64.to_radians().sin()), 22.5f64.to_radians().cos()) * 3.0;
        assert!(v.confidence(on_bisector) < 1e-6, "{}", v.confidence(on_bisector));
    }
}
