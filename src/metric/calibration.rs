//! Design for decay: a calibration table from material density to dissociation half-life, its
//! monotone inverse, and the density map that realises a designer's map of wanted half-lives.
//!
//! # Calibration table ([`Calibration`])
//! Pairs (xᵢ, yᵢ): x a line spacing s (mm) or a path length per area L (1/mm, L = c/s with c
//! strand families, 2 for a grid or the medial pattern), y a half-life t½ (s) or a rate λ (1/s,
//! t½ = ln 2/λ). Internally L ascending ↦ t½. The table must be **strictly monotone** in t½
//! (either direction), so that every half-life in range has exactly one density. Between
//! points it is piecewise linear in (L, t½) ([`Interpolation::Linear`]) or in (ln L, ln t½)
//! ([`Interpolation::LogLog`], straight for power laws such as the diffusion reference t½ ∝ L⁻²).
//! Forward and inverse are the same polyline, so they round-trip to rounding. A request
//! outside the calibrated range is an `OutOfRange` error carrying the range: the table never
//! extrapolates.
//!
//! # Density map ([`DecayDesign`])
//! The designer's wanted half-life t(x) (seconds) — a [`DensityMap`] ρ scaled onto
//! [t_lo, t_hi], or any function — becomes L(x) = calibration⁻¹(t(x)) and then
//! ρ(x) = (L(x) − L_min)/(L_max − L_min) over the calibrated L range. [`DecayDesign::material_density`]
//! wraps it in the [`MaterialDensity`] with spacings s_min = c/L_max, s_max = c/L_min, whose
//! `length_density` is then exactly L(x): what [`crate::pipeline::run_pipeline`] consumes.
//!
//! # Grid calibration by simulation ([`calibrate_grids`])
//! For lack of measured pairs, the paper's grid samples (src/grid.rs) are rendered
//! ([`crate::metric::render`]), aged by a [`DecayModel`], measured, fitted, and tabulated.
//! The model is documented there; it is a stand-in for measurements, not a material law.

use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::grid::{grid_sample, GridOptions};
use crate::mapping::{DensityMap, MaterialDensity, Rect, StrandFamilies};
use crate::metric::render::{render_polylines, RenderOptions};
use crate::metric::series::{decay_series, DecaySeries, Quantity, SeriesOptions};
use crate::metric::{gaussian_blur, measure, GreyImage, MetricOptions, Roi};
use crate::progress::Progress;
use crate::shape::TargetShape;
use glam::DVec2;
use std::sync::Arc;

/// What the table's x values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CalibrationAbscissa {
    /// Line spacing s, mm.
    #[default]
    SpacingMm,
    /// Path length per area L, 1/mm.
    LengthDensityPerMm,
}

/// What the table's y values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CalibrationResponse {
    /// Half-life t½, s.
    #[default]
    HalfLifeS,
    /// Dissociation rate λ, 1/s.
    RatePerS,
}

/// Interpolation between table points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Piecewise linear in (L, t½).
    #[default]
    Linear,
    /// Piecewise linear in (ln L, ln t½).
    LogLog,
}

/// A validated, strictly monotone calibration table (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// L, ascending, 1/mm.
    length_density: Vec<f64>,
    /// t½ at each L, s; strictly monotone.
    half_life_s: Vec<f64>,
    families: StrandFamilies,
    interpolation: Interpolation,
}

/// Relative slack at the ends of the range (so that round trips at the ends succeed).
const RANGE_SLACK: f64 = 1e-12;

impl Calibration {
    /// Builds the table from pairs `(xs[i], ys[i])`, any order of x.
    ///
    /// Errors: fewer than 2 pairs or a length mismatch (`xs`/`ys`); a value not finite and > 0
    /// (`xs[i]`, `ys[i]`); two equal x (`xs[i]`); a half-life that is not strictly monotone in L
    /// (`ys`, naming the points where it turns or repeats).
    pub fn new(
        abscissa: CalibrationAbscissa,
        xs: &[f64],
        response: CalibrationResponse,
        ys: &[f64],
        families: StrandFamilies,
        interpolation: Interpolation,
    ) -> Result<Self> {
        if xs.len() != ys.len() {
            return Err(Error::invalid("ys", format!("expected one response per x ({}), got {}", xs.len(), ys.len())));
        }
        if xs.len() < 2 {
            return Err(Error::invalid("xs", format!("a calibration needs at least 2 points, got {}", xs.len())));
        }
        let c = families.count();
        let mut pts = Vec::with_capacity(xs.len());
        for (i, (&x, &y)) in xs.iter().zip(ys).enumerate() {
            check_positive(&format!("xs[{i}]"), x)?;
            check_positive(&format!("ys[{i}]"), y)?;
            let l = match abscissa {
                CalibrationAbscissa::SpacingMm => c / x,
                CalibrationAbscissa::LengthDensityPerMm => x,
            };
            let t = match response {
                CalibrationResponse::HalfLifeS => y,
                CalibrationResponse::RatePerS => std::f64::consts::LN_2 / y,
            };
            check_finite(format_args!("xs[{i}] (as L)"), l)?;
            check_finite(format_args!("ys[{i}] (as half-life)"), t)?;
            pts.push((l, t, i));
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        for k in 1..pts.len() {
            if pts[k].0 == pts[k - 1].0 {
                return Err(Error::invalid(format!("xs[{}]", pts[k].2), format!("repeats the x of xs[{}]", pts[k - 1].2)));
            }
        }
        let increasing = pts[1].1 > pts[0].1;
        for k in 1..pts.len() {
            let (a, b) = (pts[k - 1], pts[k]);
            let ok = if increasing { b.1 > a.1 } else { b.1 < a.1 };
            if !ok {
                return Err(Error::invalid(
                    "ys",
                    format!(
                        "the half-life must be strictly monotone in the density; it is {} from L = {} to {} /mm but {} → {} s from xs[{}] to xs[{}]",
                        if increasing { "increasing" } else { "decreasing" },
                        pts[0].0,
                        pts[1].0,
                        a.1,
                        b.1,
                        a.2,
                        b.2
                    ),
                ));
            }
        }
        Ok(Calibration {
            length_density: pts.iter().map(|p| p.0).collect(),
            half_life_s: pts.iter().map(|p| p.1).collect(),
            families,
            interpolation,
        })
    }

    /// Calibrated L (1/mm, ascending) and t½ (s) at each.
    pub fn points(&self) -> (&[f64], &[f64]) {
        (&self.length_density, &self.half_life_s)
    }
    /// Strand families used to convert spacing ↔ L.
    pub fn families(&self) -> StrandFamilies {
        self.families
    }
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    /// Does the half-life grow with the density?
    pub fn increasing(&self) -> bool {
        self.half_life_s[1] > self.half_life_s[0]
    }
    /// (L_min, L_max), 1/mm.
    pub fn length_density_range(&self) -> (f64, f64) {
        (self.length_density[0], *self.length_density.last().unwrap())
    }
    /// (s_min, s_max) = (c/L_max, c/L_min), mm.
    pub fn spacing_range_mm(&self) -> (f64, f64) {
        let (lo, hi) = self.length_density_range();
        let c = self.families.count();
        (c / hi, c / lo)
    }
    /// (t½ min, t½ max), s.
    pub fn half_life_range_s(&self) -> (f64, f64) {
        let (a, b) = (self.half_life_s[0], *self.half_life_s.last().unwrap());
        (a.min(b), a.max(b))
    }

    fn forward_map(&self, v: f64) -> f64 {
        match self.interpolation {
            Interpolation::Linear => v,
            Interpolation::LogLog => v.ln(),
        }
    }
    fn inverse_map(&self, v: f64) -> f64 {
        match self.interpolation {
            Interpolation::Linear => v,
            Interpolation::LogLog => v.exp(),
        }
    }

    /// Interpolates `ys` at `x` on the polyline through (`xs`, `ys`) with `xs` strictly monotone.
    fn interp(&self, xs: &[f64], ys: &[f64], x: f64) -> f64 {
        let asc = xs[1] > xs[0];
        // Segment k: between xs[k] and xs[k+1] holding x.
        let k = if asc { xs.partition_point(|&v| v <= x) } else { xs.partition_point(|&v| v >= x) };
        let k = k.clamp(1, xs.len() - 1) - 1;
        let (x0, x1) = (self.forward_map(xs[k]), self.forward_map(xs[k + 1]));
        let (y0, y1) = (self.forward_map(ys[k]), self.forward_map(ys[k + 1]));
        let u = ((self.forward_map(x) - x0) / (x1 - x0)).clamp(0.0, 1.0);
        let y = if u == 1.0 { y1 } else { y0 + u * (y1 - y0) };
        self.inverse_map(y)
    }

    fn in_range(argument: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
        check_finite(argument, v)?;
        let slack = RANGE_SLACK * hi.abs().max(lo.abs());
        if v < lo - slack || v > hi + slack {
            return Err(Error::out_of_range(format!("{argument} (outside the calibrated range)"), v, lo, hi));
        }
        Ok(v.clamp(lo, hi))
    }

    /// t½ (s) at path length per area `length_density` (1/mm). Errors: outside the calibrated
    /// L range (`OutOfRange` naming `length_density` with the range).
    pub fn half_life_s(&self, length_density: f64) -> Result<f64> {
        let (lo, hi) = self.length_density_range();
        let l = Self::in_range("length_density", length_density, lo, hi)?;
        Ok(self.interp(&self.length_density, &self.half_life_s, l))
    }

    /// t½ (s) at line spacing `spacing_mm` (L = c/s). Errors: outside the calibrated range.
    pub fn half_life_at_spacing_s(&self, spacing_mm: f64) -> Result<f64> {
        let s = check_positive("spacing_mm", spacing_mm)?;
        let (lo, hi) = self.spacing_range_mm();
        let s = Self::in_range("spacing_mm", s, lo, hi)?;
        self.half_life_s((self.families.count() / s).clamp(self.length_density_range().0, self.length_density_range().1))
    }

    /// The inverse: L (1/mm) whose calibrated half-life is `half_life_s`. Errors: outside the
    /// calibrated half-life range (`OutOfRange` naming `half_life_s` with the range).
    pub fn length_density(&self, half_life_s: f64) -> Result<f64> {
        let (lo, hi) = self.half_life_range_s();
        let t = Self::in_range("half_life_s", half_life_s, lo, hi)?;
        Ok(self.interp(&self.half_life_s, &self.length_density, t))
    }

    /// The inverse as a spacing, mm (c / L). Errors as [`Calibration::length_density`].
    pub fn spacing_mm(&self, half_life_s: f64) -> Result<f64> {
        Ok(self.families.count() / self.length_density(half_life_s)?)
    }
}

/// A designer's wanted half-life over the plane.
#[derive(Clone)]
enum TimeMap {
    /// t = lo + ρ(x)·(hi − lo).
    Scaled { map: Arc<dyn DensityMap>, lo: f64, hi: f64 },
    /// Any function of x (s).
    Function(Arc<dyn Fn(DVec2) -> f64 + Send + Sync>),
}

/// The density map realising a wanted half-life map through a [`Calibration`] (module docs).
#[derive(Clone)]
pub struct DecayDesign {
    calibration: Calibration,
    time: TimeMap,
}

impl std::fmt::Debug for DecayDesign {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DecayDesign").field("calibration", &self.calibration).finish_non_exhaustive()
    }
}

impl DecayDesign {
    /// Wanted half-life t(x) = `half_life_min_s` + ρ(x)·(`half_life_max_s` − `half_life_min_s`)
    /// with ρ from `map` (clamped to [0, 1]; so white = the longer time). Both ends must lie in
    /// the calibrated half-life range; `min` > `max` is allowed (white = the shorter time).
    ///
    /// Errors: a bound not finite or outside the calibrated range (`OutOfRange` naming
    /// `half_life_min_s` / `half_life_max_s`).
    pub fn new(calibration: Calibration, map: Arc<dyn DensityMap>, half_life_min_s: f64, half_life_max_s: f64) -> Result<Self> {
        calibration.length_density(half_life_min_s).map_err(|e| rename(e, "half_life_min_s"))?;
        calibration.length_density(half_life_max_s).map_err(|e| rename(e, "half_life_max_s"))?;
        Ok(DecayDesign { calibration, time: TimeMap::Scaled { map, lo: half_life_min_s, hi: half_life_max_s } })
    }

    /// Wanted half-life given by any function of x (s). Values cannot be checked up front:
    /// check them with [`DecayDesign::check_over`]; [`DensityMap::density`] clamps them.
    pub fn from_fn(calibration: Calibration, half_life_s: Arc<dyn Fn(DVec2) -> f64 + Send + Sync>) -> Self {
        DecayDesign { calibration, time: TimeMap::Function(half_life_s) }
    }

    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// The wanted half-life at `p`, s.
    pub fn half_life_at(&self, p: DVec2) -> f64 {
        match &self.time {
            TimeMap::Scaled { map, lo, hi } => {
                let r = map.density(p);
                let r = if r.is_nan() { 0.0 } else { r.clamp(0.0, 1.0) };
                lo + r * (hi - lo)
            }
            TimeMap::Function(f) => f(p),
        }
    }

    /// L(p) (1/mm) for the wanted half-life at `p`. Errors: the half-life is outside the
    /// calibrated range (`OutOfRange` naming `half_life_s`, with the range).
    pub fn length_density_at(&self, p: DVec2) -> Result<f64> {
        self.calibration.length_density(self.half_life_at(p))
    }

    /// Checks the wanted half-life at the centre of every `cell_mm` cell of `shape`'s bounding
    /// box that the shape contains. Errors: the first (row-major from the min corner) point
    /// whose half-life is outside the calibrated range, naming it; bad `cell_mm`.
    pub fn check_over(&self, shape: &TargetShape, cell_mm: f64) -> Result<()> {
        let cell = check_positive("cell_mm", cell_mm)?;
        let b = shape.bbox();
        let n = (b.size() / cell).ceil().max(DVec2::ONE);
        if n.x * n.y > crate::mapping::MAX_GRID_CELLS as f64 {
            return Err(Error::out_of_range("cell count (cell_mm)", n.x * n.y, 1.0, crate::mapping::MAX_GRID_CELLS as f64));
        }
        let d = b.size() / n;
        for j in 0..n.y as usize {
            for i in 0..n.x as usize {
                let p = b.min + DVec2::new((i as f64 + 0.5) * d.x, (j as f64 + 0.5) * d.y);
                if shape.contains(p) {
                    if let Err(e) = self.length_density_at(p) {
                        return Err(Error::invalid("half_life_s", format!("at ({}, {}) mm: {e}", p.x, p.y)));
                    }
                }
            }
        }
        Ok(())
    }

    /// The [`MaterialDensity`] the pipeline consumes: this map with s_min, s_max the calibrated
    /// spacing range, so that `length_density(p)` = L(p).
    pub fn material_density(&self) -> Result<MaterialDensity> {
        let (s_min, s_max) = self.calibration.spacing_range_mm();
        MaterialDensity::new(Arc::new(self.clone()), s_min, s_max, self.calibration.families)
    }
}

impl DensityMap for DecayDesign {
    /// ρ(p) = (L(t(p)) − L_min)/(L_max − L_min); a half-life outside the calibrated range is
    /// clamped to it (NaN reads as the shortest).
    fn density(&self, p: DVec2) -> f64 {
        let (tlo, thi) = self.calibration.half_life_range_s();
        let t = self.half_life_at(p);
        let t = if t.is_nan() { tlo } else { t.clamp(tlo, thi) };
        let (lo, hi) = self.calibration.length_density_range();
        match self.calibration.length_density(t) {
            Ok(l) => ((l - lo) / (hi - lo)).clamp(0.0, 1.0),
            Err(_) => 0.0,
        }
    }
}

fn rename(e: Error, to: &str) -> Error {
    match e {
        Error::OutOfRange { value, min, max, .. } => {
            Error::OutOfRange { argument: format!("{to} (outside the calibrated range)"), value, min, max }
        }
        Error::NonFinite { value, .. } => Error::NonFinite { argument: to.into(), value },
        other => other,
    }
}

/// A stand-in for measured dissociation, two documented mechanisms with one density
/// dependence. With φ ∈ [0, 1] the sample's bead area fraction and f(φ) = (1 − φ)^γ
/// (γ = `retardation`), the photo `dt` after t₀ is
///
/// g(t) = G_σ ∗ [ ḡ + (g(t₀) − ḡ)·e^{−λ·dt} ],   λ = λ₀·f(φ),   σ² = 2·D₀·f(φ)·dt,
///
/// ḡ the image mean: dissolving material **fades** the contrast about the mean at rate λ, and
/// water **diffuses** the pattern (pure diffusion, docs/pipeline.md §9: fine patterns blur first,
/// τ = s²/(8π²D)). γ > 0 slows both where more chitosan-cellulose was deposited, in the spirit
/// of the paper's viscosity falloff (§3.2: denser regions dissociate slower). The fade changes
/// m by e^{−2λ·dt} and leaves m̃ unchanged (m̃ ignores contrast); the blur changes both.
/// γ = 0 and λ₀ = 0 is the pure-diffusion reference. None of D₀, λ₀, γ comes from the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecayModel {
    /// D₀, diffusivity in bare film, mm²/s (≥ 0).
    pub diffusivity_mm2_s: f64,
    /// λ₀, contrast fade rate in bare film, 1/s (≥ 0).
    pub fade_rate_per_s: f64,
    /// γ, exponent of (1 − φ) (≥ 0).
    pub retardation: f64,
}

impl Default for DecayModel {
    /// D₀ = 1e-7 mm²/s (σ ≈ 0.22 mm at the paper's T2 in bare film), λ₀ = ln 2 / (2·T2)
    /// (bare film halves m by T2 through the fade alone), γ = 1.
    fn default() -> Self {
        DecayModel {
            diffusivity_mm2_s: 1e-7,
            fade_rate_per_s: std::f64::consts::LN_2 / (2.0 * crate::metric::PAPER_T2_S),
            retardation: 1.0,
        }
    }
}

impl DecayModel {
    /// Pure diffusion at `diffusivity_mm2_s`: no fade, no density dependence.
    pub fn pure_diffusion(diffusivity_mm2_s: f64) -> Self {
        DecayModel { diffusivity_mm2_s, fade_rate_per_s: 0.0, retardation: 0.0 }
    }
    /// Checks the fields (`model.diffusivity_mm2_s`, `model.fade_rate_per_s`, `model.retardation`).
    pub fn validate(&self) -> Result<()> {
        check_range("model.diffusivity_mm2_s", self.diffusivity_mm2_s, 0.0, f64::MAX)?;
        check_range("model.fade_rate_per_s", self.fade_rate_per_s, 0.0, f64::MAX)?;
        check_range("model.retardation", self.retardation, 0.0, 1e3)?;
        Ok(())
    }
    /// f(φ) = (1 − φ)^γ for φ clamped to [0, 1] (NaN reads as 0).
    pub fn retardation_factor(&self, coverage: f64) -> f64 {
        let phi = if coverage.is_nan() { 0.0 } else { coverage.clamp(0.0, 1.0) };
        if self.retardation == 0.0 {
            1.0
        } else {
            (1.0 - phi).powf(self.retardation)
        }
    }
    /// σ = √(2·D₀·f(φ)·dt), mm.
    pub fn blur_sigma_mm(&self, coverage: f64, dt_s: f64) -> f64 {
        (2.0 * self.diffusivity_mm2_s * self.retardation_factor(coverage) * dt_s.max(0.0)).sqrt()
    }
    /// e^{−λ₀·f(φ)·dt}, the factor on the contrast.
    pub fn contrast_factor(&self, coverage: f64, dt_s: f64) -> f64 {
        (-self.fade_rate_per_s * self.retardation_factor(coverage) * dt_s.max(0.0)).exp()
    }
    /// The image `dt_s` seconds after `image`, for bead area fraction `coverage`.
    /// Errors: bad model, `dt_s` negative or not finite.
    pub fn evolve(&self, image: &GreyImage, coverage: f64, dt_s: f64) -> Result<GreyImage> {
        self.validate()?;
        check_range("dt_s", dt_s, 0.0, f64::MAX)?;
        let c = self.contrast_factor(coverage, dt_s);
        let faded = if c < 1.0 {
            let n = image.values().len() as f64;
            let mean = image.values().iter().sum::<f64>() / n;
            image.map(|g| mean + (g - mean) * c)?
        } else {
            image.clone()
        };
        gaussian_blur(&faded, self.blur_sigma_mm(coverage, dt_s))
    }
}

/// Bead area fraction of two crossing families of beads of width `w` at spacing `s`:
/// φ = 1 − (1 − min(w/s, 1))².
pub fn grid_coverage(bead_width_mm: f64, spacing_mm: f64) -> f64 {
    let f = (bead_width_mm / spacing_mm).clamp(0.0, 1.0);
    1.0 - (1.0 - f) * (1.0 - f)
}

/// Options of [`calibrate_grids`]. Defaults: the paper's 150 mm square with its bounding-box
/// pass, a 10 mm border of bare substrate around it, [`RenderOptions::default`] at 0.1 mm/px,
/// the metric at the render pitch with the derivative of a 0.2 mm Gaussian (so m does not hinge
/// on how sharp the rendered edges are, while the 1 mm grid keeps e^{−(2π)²·0.04} = 21 % of its
/// fundamental), the ROI 10 mm inside the outline, **m** with the through-origin fit (m̃ cannot
/// see the fade, see [`crate::metric::series`]), log-log interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct GridCalibrationOptions {
    /// Sample side, mm.
    pub size_mm: f64,
    /// Substrate shown around the sample, mm (≥ 0).
    pub border_mm: f64,
    pub render: RenderOptions,
    pub metric: MetricOptions,
    /// The ROI is the sample outline eroded by this, mm.
    pub roi_margin_mm: f64,
    /// Fit and quantity of each grid's series.
    pub series: SeriesOptions,
    pub interpolation: Interpolation,
}

impl Default for GridCalibrationOptions {
    fn default() -> Self {
        GridCalibrationOptions {
            size_mm: 150.0,
            border_mm: 10.0,
            render: RenderOptions::default().with_mm_per_px(0.1),
            metric: MetricOptions::default().with_gaussian_derivative(0.2),
            roi_margin_mm: 10.0,
            series: SeriesOptions::default().with_quantity(Quantity::M),
            interpolation: Interpolation::LogLog,
        }
    }
}

/// The result of [`calibrate_grids`]: the table and what it was made from.
#[derive(Debug, Clone)]
pub struct GridCalibration {
    pub calibration: Calibration,
    /// One series per spacing, named `s = <spacing> mm`.
    pub series: Vec<DecaySeries>,
    /// φ per spacing.
    pub coverage: Vec<f64>,
}

/// The rendered grid sample of spacing `spacing_mm` (two families + bounding box, as the
/// paper printed them) on its film, with the substrate border; and its ROI.
pub fn render_grid_sample(spacing_mm: f64, options: &GridCalibrationOptions, progress: &mut Progress) -> Result<(GreyImage, Roi)> {
    let size = check_positive("options.size_mm", options.size_mm)?;
    let border = check_range("options.border_mm", options.border_mm, 0.0, 1e6)?;
    let grid = grid_sample(DVec2::ZERO, size, size, &GridOptions::default().with_spacing(spacing_mm))?;
    let film = Rect::new(DVec2::ZERO, size, size);
    let region = Rect::new(DVec2::splat(-border), size + 2.0 * border, size + 2.0 * border);
    let render = RenderOptions { film: Some(film), ..options.render };
    let img = render_polylines(&grid.polylines, region, &render, progress)?;
    let roi = Roi::ErodedOutline { outline: TargetShape::square(size)?, margin_mm: options.roi_margin_mm };
    Ok((img, roi))
}

/// Simulated calibration from the paper's grid samples: for each spacing, render the grid,
/// age it by `model` to every time of `times_s` (the first is t₀), measure `options.series.quantity`
/// over the eroded outline, fit the half-life, and tabulate spacing → half-life.
///
/// Errors: bad spacings (`spacings_mm[i]`), times or options; any stage's error; a table that
/// is not monotone (the model and spacings do not give one density per half-life); `Cancelled`.
pub fn calibrate_grids(
    spacings_mm: &[f64],
    times_s: &[f64],
    model: &DecayModel,
    options: &GridCalibrationOptions,
    progress: &mut Progress,
) -> Result<GridCalibration> {
    model.validate()?;
    for (i, &s) in spacings_mm.iter().enumerate() {
        check_positive(&format!("spacings_mm[{i}]"), s)?;
    }
    let n = spacings_mm.len().max(1) as f64;
    let mut series = Vec::with_capacity(spacings_mm.len());
    let mut coverage = Vec::with_capacity(spacings_mm.len());
    for (k, &s) in spacings_mm.iter().enumerate() {
        let mut sub = progress.sub(k as f64 / n, (k + 1) as f64 / n);
        let (img, roi) = render_grid_sample(s, options, &mut sub.sub(0.0, 0.2))?;
        let phi = grid_coverage(options.render.bead_width_mm, s);
        let mut values = Vec::with_capacity(times_s.len());
        for (i, &t) in times_s.iter().enumerate() {
            check_finite(format_args!("times_s[{i}]"), t)?;
            let dt = t - times_s[0];
            let aged = model.evolve(&img, phi, dt.max(0.0))?;
            let m = measure(&aged, &roi, &options.metric, &mut Progress::none())?;
            values.push(options.series.quantity.of(&m));
            sub.report(0.2 + 0.8 * (i + 1) as f64 / times_s.len() as f64)?;
        }
        series.push(decay_series(&format!("s = {s} mm"), times_s, &values, &options.series)?);
        coverage.push(phi);
    }
    let half_lives: Vec<f64> = series.iter().map(|s| s.fit.half_life_s).collect();
    let calibration = Calibration::new(
        CalibrationAbscissa::SpacingMm,
        spacings_mm,
        CalibrationResponse::HalfLifeS,
        &half_lives,
        StrandFamilies::Two,
        options.interpolation,
    )?;
    Ok(GridCalibration { calibration, series, coverage })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(interp: Interpolation) -> Calibration {
        // Spacing (mm) → half-life (h): denser lasts longer.
        let h = 3600.0;
        Calibration::new(
            CalibrationAbscissa::SpacingMm,
            &[30.0, 1.0, 15.0, 5.0],
            CalibrationResponse::HalfLifeS,
            &[10.0 * h, 100.0 * h, 20.0 * h, 45.0 * h],
            StrandFamilies::Two,
            interp,
        )
        .unwrap()
    }

    #[test]
    fn table_is_sorted_by_density_and_round_trips() {
        for interp in [Interpolation::Linear, Interpolation::LogLog] {
            let c = table(interp);
            let (l, t) = c.points();
            assert_eq!(l, &[2.0 / 30.0, 2.0 / 15.0, 2.0 / 5.0, 2.0]);
            assert_eq!(t[0], 36000.0);
            assert!(c.increasing());
            for &lv in l {
                let back = c.length_density(c.half_life_s(lv).unwrap()).unwrap();
                assert!((back - lv).abs() <= 1e-12 * lv, "{interp:?} {lv} {back}");
            }
            for k in 0..=100 {
                let tt = 36000.0 + k as f64 / 100.0 * (360000.0 - 36000.0);
                let back = c.half_life_s(c.length_density(tt).unwrap()).unwrap();
                assert!((back - tt).abs() <= 1e-9 * tt, "{interp:?} {tt} {back}");
            }
            let (s0, s1) = c.spacing_range_mm();
            assert!((s0 - 1.0).abs() < 1e-12 && (s1 - 30.0).abs() < 1e-12);
            assert!((c.spacing_mm(45.0 * 3600.0).unwrap() - 5.0).abs() < 1e-12);
            assert!((c.half_life_at_spacing_s(15.0).unwrap() - 20.0 * 3600.0).abs() < 1e-6);
        }
        // Linear midpoint between L = 2/5 and 2 in t.
        let c = table(Interpolation::Linear);
        assert!((c.half_life_s(1.2).unwrap() - 72.5 * 3600.0).abs() < 1e-6);
        // Rates convert to half-lives.
        let r = Calibration::new(
            CalibrationAbscissa::LengthDensityPerMm,
            &[0.1, 1.0],
            CalibrationResponse::RatePerS,
            &[1e-4, 1e-5],
            StrandFamilies::One,
            Interpolation::Linear,
        )
        .unwrap();
        assert!((r.half_life_s(1.0).unwrap() - std::f64::consts::LN_2 * 1e5).abs() < 1e-6);
    }

    #[test]
    fn out_of_range_and_bad_tables_are_errors() {
        let c = table(Interpolation::Linear);
        let e = c.length_density(3600.0).unwrap_err();
        assert!(
            matches!(&e, Error::OutOfRange { argument, min, max, .. } if argument.starts_with("half_life_s") && *min == 36000.0 && *max == 360000.0),
            "{e}"
        );
        assert!(c.half_life_s(5.0).unwrap_err().to_string().contains("length_density"));
        assert!(c.half_life_s(f64::NAN).is_err());
        assert!(c.half_life_at_spacing_s(0.5).unwrap_err().to_string().contains("spacing_mm"));
        let bad = |xs: &[f64], ys: &[f64]| {
            Calibration::new(
                CalibrationAbscissa::SpacingMm,
                xs,
                CalibrationResponse::HalfLifeS,
                ys,
                StrandFamilies::Two,
                Interpolation::Linear,
            )
            .unwrap_err()
            .to_string()
        };
        assert!(bad(&[1.0], &[1.0]).contains("at least 2"));
        assert!(bad(&[1.0, 2.0], &[1.0]).contains("ys"));
        assert!(bad(&[1.0, 1.0], &[1.0, 2.0]).contains("xs[1]"));
        assert!(bad(&[1.0, -2.0], &[1.0, 2.0]).contains("xs[1]"));
        assert!(bad(&[1.0, 2.0], &[1.0, f64::NAN]).contains("ys[1]"));
        assert!(bad(&[1.0, 2.0, 3.0], &[1.0, 2.0, 1.5]).contains("monotone"));
        assert!(bad(&[1.0, 2.0], &[1.0, 1.0]).contains("monotone"));
    }

    #[test]
    fn design_map_realises_the_wanted_half_life() {
        let c = table(Interpolation::LogLog);
        let ramp: Arc<dyn DensityMap> = Arc::new(|p: DVec2| p.x / 150.0);
        let d = DecayDesign::new(c.clone(), ramp, 10.0 * 3600.0, 100.0 * 3600.0).unwrap();
        let md = d.material_density().unwrap();
        for x in [0.0, 37.5, 75.0, 150.0] {
            let p = DVec2::new(x, 10.0);
            let want = 10.0 * 3600.0 + x / 150.0 * 90.0 * 3600.0;
            let got = c.half_life_s(md.length_density(p)).unwrap();
            assert!((got - want).abs() < 1e-6 * want, "x {x}: {got} vs {want}");
        }
        assert_eq!(d.density(DVec2::new(0.0, 0.0)), 0.0);
        assert!((d.density(DVec2::new(150.0, 0.0)) - 1.0).abs() < 1e-12);
        let e = DecayDesign::new(c.clone(), Arc::new(|_p: DVec2| 0.5), 1.0, 100.0 * 3600.0).unwrap_err();
        assert!(e.to_string().contains("half_life_min_s"), "{e}");
        let f = DecayDesign::from_fn(c.clone(), Arc::new(|p: DVec2| if p.x > 100.0 { 1e9 } else { 50.0 * 3600.0 }));
        let e = f.check_over(&TargetShape::square(150.0).unwrap(), 10.0).unwrap_err().to_string();
        assert!(e.contains("at (105, 5) mm"), "{e}");
        assert!(DecayDesign::from_fn(c, Arc::new(|_p: DVec2| 50.0 * 3600.0))
            .check_over(&TargetShape::square(150.0).unwrap(), 10.0)
            .is_ok());
    }

    #[test]
    fn decay_model() {
        let m = DecayModel { diffusivity_mm2_s: 2.0, fade_rate_per_s: 0.1, retardation: 2.0 };
        assert_eq!(m.retardation_factor(0.5), 0.25);
        assert_eq!(m.blur_sigma_mm(0.5, 4.0), 2.0);
        assert!((m.contrast_factor(0.5, 4.0) - (-0.1f64).exp()).abs() < 1e-15);
        assert!((grid_coverage(0.5, 1.0) - 0.75).abs() < 1e-15);
        assert_eq!(grid_coverage(2.0, 1.0), 1.0);
        let bad = DecayModel { diffusivity_mm2_s: -1.0, ..m };
        assert!(bad.validate().unwrap_err().to_string().contains("diffusivity"));
        // The fade alone scales the contrast about the mean: m by c², m̃ unchanged.
        let img = GreyImage::from_values(4, 1, vec![0.0, 1.0, 0.0, 1.0], 1.0).unwrap();
        let fade = DecayModel { diffusivity_mm2_s: 0.0, fade_rate_per_s: 0.5, retardation: 0.0 };
        let out = fade.evolve(&img, 0.3, 2.0).unwrap();
        let c = (-1.0f64).exp();
        assert!((out.values()[1] - (0.5 + 0.5 * c)).abs() < 1e-15);
        assert!(fade.evolve(&img, 0.3, -1.0).unwrap_err().to_string().contains("dt_s"));
    }
}
