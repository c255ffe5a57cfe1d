//! Stage 4a — direction fields (docs/pipeline.md §4): where the strands of the pattern should run.
//!
//! A [`DirectionField`] gives a *cross* (4-RoSy) direction at every point: an angle θ in radians,
//! counter-clockwise from +x, where θ and θ + k·90° name the same cross. Sources:
//!
//! | source | angle | confidence |
//! |---|---|---|
//! | [`ConstantField`] | fixed | 1 |
//! | [`RadialField`], [`TangentialField`] | towards / around a centre | 0 at the centre |
//! | [`PolylineTangent`] | nearest segment's direction, optionally blended | coherence of the blend |
//! | [`DensityGradient`], [`DensityIsoline`] | ∇ρ / ⟂∇ρ of a [`DensityMap`](crate::mapping::DensityMap) | 0 where ∇ρ ≈ 0 |
//! | [`StructureTensorField`] | isoline direction of a grey image | coherence |
//! | [`UserSamples`] | inverse-distance blend of e^{4iθ} | coherence of the blend |
//! | [`PrincipalStress`] | ½ atan2(2σxy, σxx − σyy) | \|σ1 − σ2\| / (\|σ1\| + \|σ2\|) |
//! | [`Rotated`] | any field + a fixed offset | the inner field's |
//!
//! As crosses, radial ≡ tangential and gradient ≡ isoline (they differ by 90°); the separate
//! types exist because `angle_rad` is also read as a line direction by single-family patterns.
//!
//! [`smooth_cross_field`] turns a field sampled at mesh vertices into a smooth per-vertex cross
//! field with its singularities; [`angle_deviation_rad`] is the paper's edge-alignment criterion.
//!
//! Conventions: positions in mm; angles in radians unless the name ends in `_deg`; a cross is
//! represented as the unit complex number z = e^{4iθ} (stored as a `DVec2` (re, im)).

mod cross;
mod deviation;
mod image;
mod polymesh;
mod sources;
mod topology;

pub use cross::{smooth_cross_field, BoundaryAlignment, CrossField, CrossFieldOptions};
pub use deviation::{angle_deviation_deg, angle_deviation_rad, deviation_histogram_deg, edge_deviations_deg};
pub use image::{StructureTensorField, MAX_IMAGE_PIXELS};
pub use polymesh::{CrossFieldSampler, PolyMeshFaces};
pub use sources::{
    principal_stress_direction, ConstantField, DensityGradient, DensityIsoline, PolylineTangent, PrincipalStress, RadialField,
    StressTensor, TangentialField, UserSamples, DEFAULT_GRADIENT_FLOOR_PER_MM, DEFAULT_GRADIENT_STEP_MM, DEFAULT_IDW_POWER,
};
pub use topology::{face_index_quarters, singularities, FaceMesh, MeshTopology, Singularity};

use crate::error::{check_finite, Result};
use glam::DVec2;
use std::f64::consts::FRAC_PI_2;
use std::f64::consts::FRAC_PI_4;
use std::sync::Arc;

/// A cross (4-RoSy) direction field over the plane. Implementations must be pure and must not
/// panic for any input; for non-finite `p` they may return anything finite.
pub trait DirectionField: Send + Sync {
    /// Field angle at `p` (mm), radians counter-clockwise from +x; θ ≡ θ + k·π/2.
    fn angle_rad(&self, p: DVec2) -> f64;
    /// How much the angle at `p` can be trusted, in [0, 1]; 1 unless a source says otherwise.
    fn confidence(&self, _p: DVec2) -> f64 {
        1.0
    }
}

impl<T: DirectionField + ?Sized> DirectionField for &T {
    fn angle_rad(&self, p: DVec2) -> f64 {
        (**self).angle_rad(p)
    }
    fn confidence(&self, p: DVec2) -> f64 {
        (**self).confidence(p)
    }
}

impl<T: DirectionField + ?Sized> DirectionField for Box<T> {
    fn angle_rad(&self, p: DVec2) -> f64 {
        (**self).angle_rad(p)
    }
    fn confidence(&self, p: DVec2) -> f64 {
        (**self).confidence(p)
    }
}

impl<T: DirectionField + ?Sized> DirectionField for Arc<T> {
    fn angle_rad(&self, p: DVec2) -> f64 {
        (**self).angle_rad(p)
    }
    fn confidence(&self, p: DVec2) -> f64 {
        (**self).confidence(p)
    }
}

/// Another field turned by a fixed angle: θ(p) = θ_inner(p) + offset. The medial-graph pattern
/// meshes with the field rotated by 45° so that its strands run along the unrotated field.
#[derive(Debug, Clone)]
pub struct Rotated<F> {
    inner: F,
    offset_deg: f64,
}

impl<F: DirectionField> Rotated<F> {
    /// `offset_deg`: counter-clockwise offset in degrees (finite).
    pub fn new(inner: F, offset_deg: f64) -> Result<Self> {
        check_finite("offset_deg", offset_deg)?;
        Ok(Rotated { inner, offset_deg })
    }
    /// The offset, degrees.
    pub fn offset_deg(&self) -> f64 {
        self.offset_deg
    }
    /// The wrapped field.
    pub fn inner(&self) -> &F {
        &self.inner
    }
}

impl<F: DirectionField> DirectionField for Rotated<F> {
    fn angle_rad(&self, p: DVec2) -> f64 {
        self.inner.angle_rad(p) + self.offset_deg.to_radians()
    }
    fn confidence(&self, p: DVec2) -> f64 {
        self.inner.confidence(p)
    }
}

/// The cross at angle `theta_rad` as z = e^{4iθ} = (cos 4θ, sin 4θ).
#[inline]
pub fn cross_to_complex(theta_rad: f64) -> DVec2 {
    let (s, c) = (4.0 * theta_rad).sin_cos();
    DVec2::new(c, s)
}

/// The representative angle θ = arg(z)/4 ∈ (−π/4, π/4] of a cross given as z (any magnitude;
/// z = 0 gives 0).
#[inline]
pub fn complex_to_cross(z: DVec2) -> f64 {
    z.y.atan2(z.x) / 4.0
}

/// `angle_rad` reduced modulo π/2 into (−π/4, π/4]: the smallest rotation taking a cross onto
/// another one when `angle_rad` is their difference. Non-finite input gives NaN.
#[inline]
pub fn reduce_cross_angle(angle_rad: f64) -> f64 {
    let d = angle_rad.rem_euclid(FRAC_PI_2);
    if d > FRAC_PI_4 {
        d - FRAC_PI_2
    } else {
        d
    }
}

/// Clamps a confidence to [0, 1]; NaN reads as 0.
#[inline]
pub(crate) fn clean_confidence(c: f64) -> f64 {
    if c.is_nan() {
        0.0
    } else {
        c.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduce_and_complex_round_trip() {
        for k in -8..8 {
            let t = 0.3 + k as f64 * FRAC_PI_2;
            assert!((reduce_cross_angle(t) - 0.3).abs() < 1e-12, "k = {k}");
            assert!((complex_to_cross(cross_to_complex(t)) - 0.3).abs() < 1e-12, "k = {k}");
        }
        assert!((reduce_cross_angle(FRAC_PI_4) - FRAC_PI_4).abs() < 1e-15);
        assert!((reduce_cross_angle(-FRAC_PI_4) - FRAC_PI_4).abs() < 1e-15, "−π/4 maps to +π/4 (half-open range)");
        assert!(reduce_cross_angle(f64::NAN).is_nan());
    }

    #[test]
    fn rotated_adds_offset() {
        let f = Rotated::new(ConstantField::new(10.0).unwrap(), 45.0).unwrap();
        assert!((f.angle_rad(DVec2::ZERO).to_degrees() - 55.0).abs() < 1e-12);
        assert!(Rotated::new(ConstantField::new(10.0).unwrap(), f64::NAN).is_err());
    }
}
