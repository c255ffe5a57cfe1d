//! Stage 1 — mapping: from design intent to material density (docs/pipeline.md §1).
//!
//! A [`DensityMap`] gives ρ(x) ∈ [0, 1], the fraction of "full" material at a point (mm).
//! [`MaterialDensity`] turns ρ into path length per unit area L(x) (1/mm) from a bead
//! spacing range, interpolating linearly in L so that material scales linearly with ρ.
//!
//! Sources (each validates its inputs on construction and never panics on evaluation):
//! - [`ConstantSource`]; [`PointSource`] and [`LineSource`] with a [`RadialProfile`]
//!   (radius, peak, floor, [`Falloff`]) — formulas in [`sources`];
//! - [`GyroidSource`] ([`GyroidOptions`]) and [`FunctionSource`] (any closure, clamped) — [`function`];
//! - [`ImageSource`] (PNG/JPEG/TIFF or raw 8/16-bit grey on a [`Rect`]) — conventions in [`image_source`];
//! - [`Combine`] (max, min, add, multiply, blend) and [`Transfer`] ([`TransferCurve`]) — [`combine`];
//! - previews and grid integration ([`preview`], [`preview_shape`], [`integrate`],
//!   [`MaterialDensity::total_length`]) — [`raster`].

pub mod combine;
pub mod function;
pub mod image_source;
pub mod raster;
pub mod sources;

pub use combine::{sanitize, Combine, CombineOp, Transfer, TransferCurve};
pub use function::{FunctionSource, GyroidOptions, GyroidSource};
pub use image_source::{Alpha, ImageOptions, ImageSource, Outside, Rect, LUMA_WEIGHTS, MAX_IMAGE_PIXELS};
pub use raster::{
    encode_png, integrate, preview, preview_shape, sample_grid, sample_grid_with, write_preview_png, write_shape_preview_png, GridSamples,
    MAX_GRID_CELLS, MAX_PREVIEW_PIXELS,
};
pub use sources::{ConstantSource, Falloff, LineSource, PointSource, RadialProfile, GAUSSIAN_SIGMAS_PER_RADIUS};

use crate::error::{check_positive, Error, Result};
use glam::DVec2;
use std::sync::Arc;

/// A scalar field ρ(x) ∈ [0, 1] over the plane (x in mm). Implementations must be pure
/// (same x → same value) and return values in [0, 1] for finite x.
pub trait DensityMap: Send + Sync {
    /// ρ at `p` (mm).
    fn density(&self, p: DVec2) -> f64;
}

impl<F: Fn(DVec2) -> f64 + Send + Sync> DensityMap for F {
    fn density(&self, p: DVec2) -> f64 {
        self(p)
    }
}

/// How many families of parallel strands the pattern lays down; fixes L = strands / s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StrandFamilies {
    /// Parallel lines at spacing s: L = 1/s.
    One,
    /// Two crossing families (a grid, or the medial-graph pattern) at spacing s: L = 2/s.
    #[default]
    Two,
}

impl StrandFamilies {
    /// Strand families per unit of 1/s.
    pub fn count(self) -> f64 {
        match self {
            StrandFamilies::One => 1.0,
            StrandFamilies::Two => 2.0,
        }
    }
}

/// Material density L(x) (path length per area, 1/mm) derived from a density map:
/// ρ = 1 ↦ spacing `s_min`, ρ = 0 ↦ `s_max`, linear in L between them.
#[derive(Clone)]
pub struct MaterialDensity {
    map: Arc<dyn DensityMap>,
    s_min: f64,
    s_max: f64,
    families: StrandFamilies,
    /// L at ρ = 0 and ρ = 1 (c/s_max, c/s_min), precomputed for [`MaterialDensity::length_density`].
    l_lo: f64,
    l_hi: f64,
}

impl std::fmt::Debug for MaterialDensity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MaterialDensity").field("s_min", &self.s_min).field("s_max", &self.s_max).field("families", &self.families).finish()
    }
}

impl MaterialDensity {
    /// `s_min`, `s_max`: bead spacing (mm) at ρ = 1 and ρ = 0; 0 < s_min ≤ s_max.
    pub fn new(map: Arc<dyn DensityMap>, s_min: f64, s_max: f64, families: StrandFamilies) -> Result<Self> {
        check_positive("s_min", s_min)?;
        check_positive("s_max", s_max)?;
        if s_min > s_max {
            return Err(Error::invalid("s_min", format!("must be <= s_max ({s_max}), got {s_min}")));
        }
        let c = families.count();
        Ok(MaterialDensity { map, s_min, s_max, families, l_lo: c / s_max, l_hi: c / s_min })
    }
    /// Spacing range (s_min, s_max), mm.
    pub fn spacing_range(&self) -> (f64, f64) {
        (self.s_min, self.s_max)
    }
    /// Strand families (fixes L = families / s).
    pub fn families(&self) -> StrandFamilies {
        self.families
    }
    /// The underlying ρ map.
    pub fn map(&self) -> &Arc<dyn DensityMap> {
        &self.map
    }
    /// ρ(p), clamped to [0, 1] (NaN from a user map reads as 0).
    pub fn density(&self, p: DVec2) -> f64 {
        let r = self.map.density(p);
        if r.is_nan() {
            0.0
        } else {
            r.clamp(0.0, 1.0)
        }
    }
    /// L(p) = c/s_max + ρ(p)·(c/s_min − c/s_max), 1/mm.
    #[inline]
    pub fn length_density(&self, p: DVec2) -> f64 {
        let (lo, hi) = (self.l_lo, self.l_hi);
        lo + self.density(p) * (hi - lo)
    }
    /// Local bead spacing s(p) = c / L(p), mm.
    pub fn spacing(&self, p: DVec2) -> f64 {
        self.families.count() / self.length_density(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_density_at_zero_half_one_for_both_families() {
        for (fam, c) in [(StrandFamilies::One, 1.0), (StrandFamilies::Two, 2.0)] {
            for (rho, want) in [(0.0, c / 30.0), (0.5, c / 30.0 + 0.5 * (c / 1.0 - c / 30.0)), (1.0, c / 1.0)] {
                let m = MaterialDensity::new(Arc::new(move |_p: DVec2| rho), 1.0, 30.0, fam).unwrap();
                let l = m.length_density(DVec2::ZERO);
                assert!((l - want).abs() < 1e-15, "{fam:?} rho {rho}: {l} vs {want}");
                assert!((m.spacing(DVec2::ZERO) - c / want).abs() < 1e-12);
            }
        }
        // Spacing at the ends of the range, and ρ = ½ lies at the harmonic mean in s.
        let m = MaterialDensity::new(Arc::new(|_p: DVec2| 0.5), 2.0, 6.0, StrandFamilies::Two).unwrap();
        assert!((m.spacing(DVec2::ZERO) - 3.0).abs() < 1e-12);
        // Out-of-range and NaN maps are clamped.
        let m = MaterialDensity::new(Arc::new(|_p: DVec2| f64::NAN), 1.0, 4.0, StrandFamilies::One).unwrap();
        assert_eq!(m.length_density(DVec2::ZERO), 0.25);
        let m = MaterialDensity::new(Arc::new(|_p: DVec2| 9.0), 1.0, 4.0, StrandFamilies::One).unwrap();
        assert_eq!(m.length_density(DVec2::ZERO), 1.0);
        assert!(MaterialDensity::new(Arc::new(|_p: DVec2| 0.5), 5.0, 4.0, StrandFamilies::One).is_err());
        assert!(MaterialDensity::new(Arc::new(|_p: DVec2| 0.5), 0.0, 4.0, StrandFamilies::One).is_err());
    }
}
