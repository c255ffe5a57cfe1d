//! The dissociation metric (paper §3.1, docs/pipeline.md §9): m = ∫|∇g|² dA on photographs, its
//! time series, synthetic depositions to test it on, and the calibration that turns a wanted
//! dissociation time back into the material density the pipeline prints.
//!
//! # What [`measure`] computes
//! 1. **Grey image** g ([`GreyImage`]): decoded photo or pixel buffer, g ∈ [0, 1]
//!    (dimensionless), placed in mm at a pitch p (mm/px) given by the caller's calibration.
//! 2. **Resampling** to [`MetricOptions::mm_per_px`] by area averaging ([`resample`]), so that
//!    photos taken at different distances are compared at one physical resolution.
//! 3. **Derivative** ([`Derivative`]): central differences, or the derivative of a Gaussian at
//!    σ mm; |∇g|² in mm⁻².
//! 4. **Region** ([`Roi`]): whole image, rectangle, polygon, or the sample outline eroded by a
//!    margin. A = (pixels in the region) · p², mm².
//! 5. **Sums** (midpoint rule over pixel cells):
//!    - m = Σ |∇g|²·p² ≈ ∫_ROI |∇g|² dA. Units: (grey units)² · mm⁻² · mm² — for g ∈ [0, 1]
//!      m is a dimensionless number (it is twice the Dirichlet energy of g);
//!    - m / A (mm⁻²), the mean squared gradient, comparable between regions of different size;
//!    - m̃ = m / ∫(g − ḡ)² dA with ḡ the region's mean grey; ∫(g − ḡ)² dA is in mm², so m̃ is
//!      in mm⁻². m̃ is the power-weighted mean squared wavenumber of g over the region: it is
//!      invariant to gain and offset (exposure, white balance between two photos), and equals k²
//!      for a pure sinusoid of wavenumber k whatever its amplitude or blur.
//!
//! # Noise floor ([`MetricOptions::noise_patch`])
//! Model: the photo is g = s + n, with s the scene and n zero-mean noise, stationary over the
//! photo and uncorrelated with s. Then E|∇g|² = |∇s|² + e_n everywhere, with e_n = E|∇n|² the
//! noise's gradient energy per unit area (mm⁻²; the operator is linear and shift-invariant),
//! and E(g − ḡ)² gains the noise variance v_n. On a patch where the scene is flat, |∇g|² = |∇n|²,
//! so the patch gives ê_n = (1/A_patch)·Σ_patch |∇g|²·p² and v̂_n = mean_patch (g − ḡ_patch)².
//! The correction subtracts both over the region: m = m_raw − ê_n·A and
//! ∫(g − ḡ)² = V_raw − v̂_n·A, and m̃ is their ratio. The patch is measured on the same resampled
//! image with the same operator; choose it flat, in the same lighting, and at least the
//! operator's support (1 px, or 4σ) away from edges. A corrected value ≤ 0 means the region is
//! no rougher than the flat patch: it carries no signal above the noise.
//!
//! # Submodules
//! [`image`] (decoding, resampling), [`filter`] (blur, derivatives), [`roi`], [`series`] (time
//! series, exponential fit, CSV), [`plot`] (SVG and PNG figures), [`render`] (synthetic
//! depositions), [`calibration`] (design for decay).

pub mod calibration;
pub mod filter;
mod font;
pub mod image;
pub mod plot;
pub mod render;
pub mod roi;
pub mod series;

pub use calibration::{
    calibrate_grids, grid_coverage, render_grid_sample, Calibration, CalibrationAbscissa, CalibrationResponse, DecayDesign, DecayModel,
    GridCalibration, GridCalibrationOptions, Interpolation,
};
pub use filter::{gaussian_blur, Derivative};
pub use image::{resample, Channels, GreyImage, MAX_PIXELS};
pub use plot::{plot_png, plot_svg, write_plot_png, write_plot_svg, PlotOptions, PlotPanel, TimeUnit};
pub use render::{render_deposition, render_polylines, render_toolpath, RenderOptions};
pub use roi::Roi;
pub use series::{
    decay_series, diffusion_time_constant_s, fits_csv, measure_series, series_csv, write_fits_csv, write_series_csv, DecaySeries,
    ExponentialFit, FitModel, Quantity, SeriesOptions, PAPER_T1_S, PAPER_T2_S,
};

use crate::error::{check_positive, Result};
use crate::mapping::{Alpha, Rect};
use crate::progress::Progress;
use std::path::Path;

/// Options of [`measure`]. `Default`: the image's own pitch, central differences, no noise floor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MetricOptions {
    /// Resample to this pitch (mm/px, > 0) by area averaging first; `None` = as given.
    pub mm_per_px: Option<f64>,
    pub derivative: Derivative,
    /// A flat patch (mm, inside the image) for the noise-floor correction; `None` = no correction.
    pub noise_patch: Option<Rect>,
}

impl MetricOptions {
    /// Resample to `mm_per_px` first.
    pub fn with_mm_per_px(mut self, mm_per_px: f64) -> Self {
        self.mm_per_px = Some(mm_per_px);
        self
    }
    /// Use this derivative operator.
    pub fn with_derivative(mut self, derivative: Derivative) -> Self {
        self.derivative = derivative;
        self
    }
    /// Derivative of a Gaussian at `sigma_mm`.
    pub fn with_gaussian_derivative(mut self, sigma_mm: f64) -> Self {
        self.derivative = Derivative::DerivativeOfGaussian { sigma_mm };
        self
    }
    /// Correct for the noise floor measured on `patch`.
    pub fn with_noise_patch(mut self, patch: Rect) -> Self {
        self.noise_patch = Some(patch);
        self
    }
    /// Checks the fields; errors name them (`options.mm_per_px`, `options.derivative.sigma_mm`,
    /// `noise_patch.*`).
    pub fn validate(&self) -> Result<()> {
        if let Some(p) = self.mm_per_px {
            check_positive("options.mm_per_px", p)?;
        }
        if let Derivative::DerivativeOfGaussian { sigma_mm } = self.derivative {
            check_positive("options.derivative.sigma_mm", sigma_mm)?;
        }
        if let Some(r) = self.noise_patch {
            r.validate("noise_patch")?;
        }
        Ok(())
    }
}

/// The noise floor measured on the flat patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseFloor {
    /// ê_n: mean |∇g|² over the patch, mm⁻².
    pub gradient_energy_per_area: f64,
    /// v̂_n: variance of g over the patch (grey units², dimensionless for g ∈ [0, 1]).
    pub variance: f64,
    /// Pixels in the patch.
    pub pixels: usize,
}

/// One measurement (see the module documentation for every formula and unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// m = ∫|∇g|² dA after the noise correction (dimensionless for g ∈ [0, 1]).
    pub m: f64,
    /// m / A, mm⁻².
    pub m_per_area: f64,
    /// m̃ = m / ∫(g − ḡ)² dA (both noise-corrected), mm⁻²; NaN when g is constant over the region.
    pub m_tilde: f64,
    /// m before the noise correction.
    pub m_raw: f64,
    /// ∫(g − ḡ)² dA after the noise correction, mm².
    pub variance_integral: f64,
    /// ∫(g − ḡ)² dA before the noise correction, mm².
    pub variance_integral_raw: f64,
    /// ḡ, the region's mean grey.
    pub mean_grey: f64,
    /// A, mm².
    pub area_mm2: f64,
    /// Pixels in the region.
    pub pixels: usize,
    /// Pitch the metric was computed at, mm/px.
    pub mm_per_px: f64,
    pub noise: Option<NoiseFloor>,
}

/// Σ over masked pixels of `f(value)`, in fixed row order (per-row partial sums).
fn masked_sum(values: &[f64], mask: &[bool], w: usize, f: impl Fn(f64) -> f64 + Sync) -> f64 {
    use rayon::prelude::*;
    let rows: Vec<f64> = values
        .par_chunks(w)
        .zip(mask.par_chunks(w))
        .map(|(v, m)| v.iter().zip(m).filter(|(_, &k)| k).map(|(&x, _)| f(x)).sum::<f64>())
        .collect();
    rows.iter().sum()
}

/// (pixels, mean, Σ (g − mean)²) over a mask.
fn moments(values: &[f64], mask: &[bool], w: usize) -> (usize, f64, f64) {
    let n = mask.iter().filter(|&&m| m).count();
    let mean = masked_sum(values, mask, w, |v| v) / n as f64;
    let ss = masked_sum(values, mask, w, |v| (v - mean) * (v - mean));
    (n, mean, ss)
}

/// Measures the dissociation metric of `image` over `roi` (see the module documentation).
///
/// Inputs: `image` (g, positioned in mm); `roi` in the image's frame (mm), inside the image
/// after resampling; `options`. Output: a [`Measurement`]. Cost: O(pixels) for central
/// differences, O(pixels · σ/p) for the Gaussian derivative.
///
/// Errors: bad options (naming the field); a ROI or noise patch that is invalid, outside the
/// image or holds no pixel centre (`roi`, `noise_patch`); σ below half a pixel; `Cancelled`.
pub fn measure(image: &GreyImage, roi: &Roi, options: &MetricOptions, progress: &mut Progress) -> Result<Measurement> {
    options.validate()?;
    progress.report(0.0)?;
    let resampled;
    let img = match options.mm_per_px {
        Some(p) => {
            resampled = resample(image, p).map_err(|e| rename(e, "mm_per_px", "options.mm_per_px"))?;
            &resampled
        }
        None => image,
    };
    let mask = roi::roi_mask("roi", img, roi)?;
    let patch_mask = match options.noise_patch {
        Some(r) => Some(roi::roi_mask("noise_patch", img, &Roi::Rect(r))?),
        None => None,
    };
    progress.report(0.3)?;
    let energy = filter::gradient_energy(img, options.derivative)?;
    progress.report(0.8)?;
    let w = img.width() as usize;
    let da = img.pixel_area_mm2();
    let (pixels, mean_grey, ss) = moments(img.values(), &mask, w);
    let area = pixels as f64 * da;
    let m_raw = masked_sum(&energy, &mask, w, |e| e) * da;
    let v_raw = ss * da;
    let noise = patch_mask.map(|pm| {
        let (n, _, pss) = moments(img.values(), &pm, w);
        let e = masked_sum(&energy, &pm, w, |e| e) / n as f64;
        NoiseFloor { gradient_energy_per_area: e, variance: pss / n as f64, pixels: n }
    });
    let (m, v) = match noise {
        Some(nf) => (m_raw - nf.gradient_energy_per_area * area, v_raw - nf.variance * area),
        None => (m_raw, v_raw),
    };
    let m_tilde = if v != 0.0 { m / v } else { f64::NAN };
    progress.report(1.0)?;
    Ok(Measurement {
        m,
        m_per_area: m / area,
        m_tilde,
        m_raw,
        variance_integral: v,
        variance_integral_raw: v_raw,
        mean_grey,
        area_mm2: area,
        pixels,
        mm_per_px: img.mm_per_px(),
        noise,
    })
}

/// [`measure`] on a photo file (PNG, JPEG, TIFF; 8/16 bit; grey or colour) taken at
/// `mm_per_px`, its lower-left corner at the origin. Errors as [`GreyImage::open`] and [`measure`].
pub fn measure_file(
    path: impl AsRef<Path>,
    mm_per_px: f64,
    alpha: Alpha,
    roi: &Roi,
    options: &MetricOptions,
    progress: &mut Progress,
) -> Result<Measurement> {
    let img = GreyImage::open(path, mm_per_px, alpha)?;
    measure(&img, roi, options, progress)
}

/// Renames the argument of an error (for errors of a helper called on an option).
fn rename(e: crate::Error, from: &str, to: &str) -> crate::Error {
    use crate::Error as E;
    match e {
        E::InvalidArgument { argument, message } if argument == from => E::InvalidArgument { argument: to.into(), message },
        E::NonFinite { argument, value } if argument == from => E::NonFinite { argument: to.into(), value },
        E::OutOfRange { argument, value, min, max } if argument == from => E::OutOfRange { argument: to.into(), value, min, max },
        other => other,
    }
}
