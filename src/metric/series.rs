//! Time series of the metric: photos at times t₀ < t₁ < … → the ratio q(t)/q(t₀) of a measured
//! quantity q (m̃ by default), an exponential fit and its half-life; CSV output.
//!
//! # Fit
//! With τᵢ = tᵢ − t₀ and rᵢ = q(tᵢ)/q(t₀) (so r₀ = 1), least squares on yᵢ = ln rᵢ:
//! - [`FitModel::ThroughOrigin`] (default): y = −λτ, λ = −Σ τᵢ yᵢ / Σ τᵢ² — the model the
//!   normalisation implies (r(t₀) = 1); exact through two photos, as in the paper (T1, T2).
//! - [`FitModel::FreeIntercept`]: y = a − λτ by ordinary least squares (needs ≥ 2 photos; a
//!   noisy first photo then does not pin the curve).
//!
//! Half-life t½ = ln 2 / λ (seconds); λ ≤ 0 (no decay) gives t½ = +∞. R² = 1 − SS_res/SS_tot
//! on y (1 when the fit is exact, e.g. two photos; 0 when SS_tot = 0 and the fit is not exact).
//!
//! **Which quantity.** m̃ is the power-weighted mean squared wavenumber of the image, so it
//! ignores any change of contrast (by design: exposure differs between photos) and falls under
//! blur only while the pattern's harmonics die: a periodic pattern of spacing s blurred far
//! enough keeps m̃ ≈ (2π/s)², the square of its fundamental, however faint it gets. m follows
//! the loss of contrast and the blur together but needs photos of equal exposure. Both are
//! available ([`Quantity`]); m̃ is the default.
//!
//! Times are seconds; the paper's two photos are [`PAPER_T1_S`] = 0 and [`PAPER_T2_S`] =
//! 2 d 18 h 18 min = 238 680 s.
//!
//! The pure-diffusion reference (docs/pipeline.md §9): a sinusoidal pattern of spacing s under
//! ∂g/∂t = D Δg loses m as e^{−2Dk²t} with k = 2π/s, i.e. with time constant
//! τ = s²/(8π²D) ([`diffusion_time_constant_s`]); finer patterns blur away first.

use crate::error::{check_finite, check_positive, Error, Result};
use crate::metric::{measure, GreyImage, Measurement, MetricOptions, Roi};
use crate::progress::Progress;
use std::fmt::Write as _;
use std::path::Path;

/// The paper's first photo, s (T1 = 0 h 0 min).
pub const PAPER_T1_S: f64 = 0.0;
/// The paper's second photo, s (T2 = 2 days 18 h 18 min).
pub const PAPER_T2_S: f64 = ((2 * 24 + 18) * 3600 + 18 * 60) as f64;

/// Which exponential is fitted to ln(q(t)/q(t₀)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitModel {
    /// ln r = −λ(t − t₀).
    #[default]
    ThroughOrigin,
    /// ln r = a − λ(t − t₀).
    FreeIntercept,
}

/// Which measured quantity a series follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quantity {
    /// m̃ = m / ∫(g − ḡ)², mm⁻² (gain- and offset-invariant; default).
    #[default]
    MTilde,
    /// m, dimensionless (the paper's number).
    M,
    /// m per unit area, mm⁻².
    MPerArea,
}

impl Quantity {
    /// The quantity's value in a measurement.
    pub fn of(self, m: &Measurement) -> f64 {
        match self {
            Quantity::MTilde => m.m_tilde,
            Quantity::M => m.m,
            Quantity::MPerArea => m.m_per_area,
        }
    }
    /// Short name used in CSV headers: `m_tilde`, `m`, `m_per_area`.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::MTilde => "m_tilde",
            Quantity::M => "m",
            Quantity::MPerArea => "m_per_area",
        }
    }
}

/// Options of [`decay_series`] and [`measure_series`]. Default: m̃, through-origin fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SeriesOptions {
    pub fit: FitModel,
    /// The quantity [`measure_series`] follows (and the label [`decay_series`] gives its values).
    pub quantity: Quantity,
}

impl SeriesOptions {
    /// Fit with this model.
    pub fn with_fit(mut self, fit: FitModel) -> Self {
        self.fit = fit;
        self
    }
    /// Follow this quantity.
    pub fn with_quantity(mut self, quantity: Quantity) -> Self {
        self.quantity = quantity;
        self
    }
}

/// The fitted exponential r(t) = e^{a − λ(t − t₀)}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialFit {
    /// λ, 1/s (positive = decaying).
    pub rate_per_s: f64,
    /// ln 2 / λ, s; +∞ when λ ≤ 0.
    pub half_life_s: f64,
    /// a (0 for [`FitModel::ThroughOrigin`]).
    pub ln_intercept: f64,
    /// Coefficient of determination on ln r.
    pub r_squared: f64,
    pub model: FitModel,
}

impl ExponentialFit {
    /// The fitted ratio at `dt_s` seconds after t₀.
    pub fn ratio_at(&self, dt_s: f64) -> f64 {
        (self.ln_intercept - self.rate_per_s * dt_s).exp()
    }
}

/// One sample's series: times, values, ratios to the first value, and the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct DecaySeries {
    /// Sample name (CSV, plot legend).
    pub name: String,
    /// Strictly increasing, s.
    pub times_s: Vec<f64>,
    /// q(tᵢ), > 0.
    pub values: Vec<f64>,
    /// q(tᵢ)/q(t₀).
    pub ratios: Vec<f64>,
    pub fit: ExponentialFit,
    /// What the values are (for headers), from [`SeriesOptions::quantity`].
    pub quantity: Quantity,
}

/// Builds a series from measured values and fits it (see the module documentation).
///
/// Inputs: `times_s` (s, finite, strictly increasing, ≥ 2 of them) and `values` (same length,
/// finite and > 0). Errors: `InvalidArgument`/`NonFinite` naming `times_s[i]` / `values[i]`,
/// a length mismatch (`values`), fewer than 2 points (`times_s`).
pub fn decay_series(name: &str, times_s: &[f64], values: &[f64], options: &SeriesOptions) -> Result<DecaySeries> {
    if values.len() != times_s.len() {
        return Err(Error::invalid("values", format!("expected one value per time ({}), got {}", times_s.len(), values.len())));
    }
    if times_s.len() < 2 {
        return Err(Error::invalid("times_s", format!("a series needs at least 2 photos, got {}", times_s.len())));
    }
    for (i, &t) in times_s.iter().enumerate() {
        check_finite(format_args!("times_s[{i}]"), t)?;
        if i > 0 && !(t > times_s[i - 1]) {
            return Err(Error::invalid(format!("times_s[{i}]"), format!("times must increase strictly, got {t} after {}", times_s[i - 1])));
        }
    }
    for (i, &v) in values.iter().enumerate() {
        check_positive(&format!("values[{i}]"), v)?;
    }
    let t0 = times_s[0];
    let ratios: Vec<f64> = values.iter().map(|v| v / values[0]).collect();
    let tau: Vec<f64> = times_s.iter().map(|t| t - t0).collect();
    let y: Vec<f64> = ratios.iter().map(|r| r.ln()).collect();
    let n = tau.len() as f64;
    let (a, lambda) = match options.fit {
        FitModel::ThroughOrigin => {
            let stt: f64 = tau.iter().map(|t| t * t).sum();
            let sty: f64 = tau.iter().zip(&y).map(|(t, y)| t * y).sum();
            (0.0, -sty / stt)
        }
        FitModel::FreeIntercept => {
            let mt = tau.iter().sum::<f64>() / n;
            let my = y.iter().sum::<f64>() / n;
            let stt: f64 = tau.iter().map(|t| (t - mt) * (t - mt)).sum();
            let sty: f64 = tau.iter().zip(&y).map(|(t, y)| (t - mt) * (y - my)).sum();
            let slope = sty / stt;
            (my - slope * mt, -slope)
        }
    };
    let my = y.iter().sum::<f64>() / n;
    let ss_tot: f64 = y.iter().map(|v| (v - my) * (v - my)).sum();
    let ss_res: f64 = tau.iter().zip(&y).map(|(t, v)| (v - (a - lambda * t)).powi(2)).sum();
    let scale = y.iter().map(|v| v * v).sum::<f64>().max(f64::MIN_POSITIVE);
    let r_squared = if ss_res <= 1e-24 * scale {
        1.0
    } else if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        0.0
    };
    let half_life_s = if lambda > 0.0 { std::f64::consts::LN_2 / lambda } else { f64::INFINITY };
    Ok(DecaySeries {
        name: name.to_string(),
        times_s: times_s.to_vec(),
        values: values.to_vec(),
        ratios,
        fit: ExponentialFit { rate_per_s: lambda, half_life_s, ln_intercept: a, r_squared, model: options.fit },
        quantity: options.quantity,
    })
}

/// Measures every photo of one sample over the same `roi` and fits the series of
/// `options.quantity`.
///
/// Inputs: `images[i]` taken at `times_s[i]` (same length); the same `roi` and `metric`
/// options for all. Output: the series and each photo's [`Measurement`]. Errors: a length
/// mismatch (`images`), any error of [`measure`] (prefixed with the photo index in
/// `InvalidArgument` messages) or of [`decay_series`]; `Cancelled`.
pub fn measure_series(
    name: &str,
    images: &[GreyImage],
    times_s: &[f64],
    roi: &Roi,
    metric: &MetricOptions,
    options: &SeriesOptions,
    progress: &mut Progress,
) -> Result<(DecaySeries, Vec<Measurement>)> {
    if images.len() != times_s.len() {
        return Err(Error::invalid("images", format!("expected one photo per time ({}), got {}", times_s.len(), images.len())));
    }
    let n = images.len().max(1) as f64;
    let mut out = Vec::with_capacity(images.len());
    for (i, img) in images.iter().enumerate() {
        let mut sub = progress.sub(i as f64 / n, (i + 1) as f64 / n);
        let m = measure(img, roi, metric, &mut sub).map_err(|e| match e {
            Error::InvalidArgument { argument, message } => Error::InvalidArgument { argument, message: format!("photo {i}: {message}") },
            other => other,
        })?;
        out.push(m);
    }
    let values: Vec<f64> = out.iter().map(|m| options.quantity.of(m)).collect();
    Ok((decay_series(name, times_s, &values, options)?, out))
}

/// The pure-diffusion time constant τ = s²/(8π²D) (s) of a pattern of spacing `spacing_mm`
/// under diffusivity `diffusivity_mm2_s` (mm²/s). Errors: either not finite and > 0.
pub fn diffusion_time_constant_s(spacing_mm: f64, diffusivity_mm2_s: f64) -> Result<f64> {
    let s = check_positive("spacing_mm", spacing_mm)?;
    let d = check_positive("diffusivity_mm2_s", diffusivity_mm2_s)?;
    Ok(s * s / (8.0 * std::f64::consts::PI * std::f64::consts::PI * d))
}

/// Shortest round-trip form of a float (`inf` for +∞), for CSV.
fn num(v: f64) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else {
        format!("{v:?}")
    }
}

/// CSV, one row per photo: `sample,time_s,time_h,<quantity>,ratio,fitted_ratio`
/// (quantity named after the first series). Sample names are quoted when they hold `,` or `"`.
pub fn series_csv(series: &[DecaySeries]) -> String {
    let q = series.first().map(|s| s.quantity).unwrap_or_default();
    let mut out = format!("sample,time_s,time_h,{},ratio,fitted_ratio\n", q.name());
    for s in series {
        for i in 0..s.times_s.len() {
            let dt = s.times_s[i] - s.times_s[0];
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                quote(&s.name),
                num(s.times_s[i]),
                num(s.times_s[i] / 3600.0),
                num(s.values[i]),
                num(s.ratios[i]),
                num(s.fit.ratio_at(dt))
            );
        }
    }
    out
}

/// CSV, one row per series:
/// `sample,quantity,model,rate_per_s,rate_per_day,half_life_s,half_life_h,ln_intercept,r_squared,photos`.
pub fn fits_csv(series: &[DecaySeries]) -> String {
    let mut out = String::from("sample,quantity,model,rate_per_s,rate_per_day,half_life_s,half_life_h,ln_intercept,r_squared,photos\n");
    for s in series {
        let f = &s.fit;
        let model = match f.model {
            FitModel::ThroughOrigin => "through_origin",
            FitModel::FreeIntercept => "free_intercept",
        };
        let _ = writeln!(
            out,
            "{},{},{model},{},{},{},{},{},{},{}",
            quote(&s.name),
            s.quantity.name(),
            num(f.rate_per_s),
            num(f.rate_per_s * 86400.0),
            num(f.half_life_s),
            num(f.half_life_s / 3600.0),
            num(f.ln_intercept),
            num(f.r_squared),
            s.times_s.len()
        );
    }
    out
}

fn quote(name: &str) -> String {
    if name.contains([',', '"', '\n']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// Writes [`series_csv`] to `path` (`Io` error naming it).
pub fn write_series_csv(path: impl AsRef<Path>, series: &[DecaySeries]) -> Result<()> {
    crate::io::write_text(path.as_ref(), &series_csv(series))
}

/// Writes [`fits_csv`] to `path` (`Io` error naming it).
pub fn write_fits_csv(path: impl AsRef<Path>, series: &[DecaySeries]) -> Result<()> {
    crate::io::write_text(path.as_ref(), &fits_csv(series))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_times() {
        assert_eq!(PAPER_T2_S, 238_680.0);
        assert_eq!(PAPER_T2_S, 2.0 * 86400.0 + 18.0 * 3600.0 + 18.0 * 60.0);
    }

    #[test]
    fn exact_exponential_is_recovered_by_both_fits() {
        let lambda = 2.0e-6;
        let t = [100.0, 5000.0, 90_000.0, PAPER_T2_S + 100.0];
        let v: Vec<f64> = t.iter().map(|t| 3.0 * (-lambda * (t - 100.0)).exp()).collect();
        for fit in [FitModel::ThroughOrigin, FitModel::FreeIntercept] {
            let s = decay_series("a", &t, &v, &SeriesOptions::default().with_fit(fit)).unwrap();
            assert!((s.fit.rate_per_s - lambda).abs() < 1e-15, "{fit:?} {}", s.fit.rate_per_s);
            assert!((s.fit.half_life_s - std::f64::consts::LN_2 / lambda).abs() < 1e-6);
            assert!(s.fit.ln_intercept.abs() < 1e-12);
            assert_eq!(s.fit.r_squared, 1.0);
            assert_eq!(s.ratios[0], 1.0);
        }
        // Two photos (the paper): the through-origin fit passes through the second.
        let s = decay_series("b", &[PAPER_T1_S, PAPER_T2_S], &[2.0, 1.0], &SeriesOptions::default()).unwrap();
        assert!((s.fit.half_life_s - PAPER_T2_S).abs() < 1e-6);
        // No decay → infinite half-life.
        let s = decay_series("c", &[0.0, 1.0], &[1.0, 1.5], &SeriesOptions::default()).unwrap();
        assert!(s.fit.rate_per_s < 0.0 && s.fit.half_life_s == f64::INFINITY);
    }

    #[test]
    fn noisy_fit_is_least_squares() {
        // y = ln r: 0, -1.1, -1.9 at τ = 0, 1, 2. Through origin: λ = (1.1 + 3.8)/5 = 0.98.
        let v = [1.0, (-1.1f64).exp(), (-1.9f64).exp()];
        let s = decay_series("n", &[0.0, 1.0, 2.0], &v, &SeriesOptions::default()).unwrap();
        assert!((s.fit.rate_per_s - 0.98).abs() < 1e-12);
        let s = decay_series("n", &[0.0, 1.0, 2.0], &v, &SeriesOptions::default().with_fit(FitModel::FreeIntercept)).unwrap();
        assert!((s.fit.rate_per_s - 0.95).abs() < 1e-12 && (s.fit.ln_intercept + 0.05).abs() < 1e-12);
        assert!(s.fit.r_squared > 0.99 && s.fit.r_squared < 1.0);
    }

    #[test]
    fn bad_series_are_errors() {
        let o = SeriesOptions::default();
        let e = |t: &[f64], v: &[f64]| decay_series("x", t, v, &o).unwrap_err().to_string();
        assert!(e(&[0.0], &[1.0]).contains("at least 2"));
        assert!(e(&[0.0, 1.0], &[1.0]).contains("values"));
        assert!(e(&[0.0, 0.0], &[1.0, 1.0]).contains("times_s[1]"));
        assert!(e(&[0.0, f64::NAN], &[1.0, 1.0]).contains("times_s[1]"));
        assert!(e(&[0.0, 1.0], &[1.0, 0.0]).contains("values[1]"));
        assert!(e(&[0.0, 1.0], &[f64::NAN, 1.0]).contains("values[0]"));
        assert!(diffusion_time_constant_s(0.0, 1.0).is_err());
        let tau = diffusion_time_constant_s(5.0, 1e-4).unwrap();
        assert!((tau - 25.0 / (8.0 * std::f64::consts::PI.powi(2) * 1e-4)).abs() < 1e-9);
    }

    #[test]
    fn csv_layout() {
        let s = decay_series("b,1", &[0.0, 3600.0], &[2.0, 1.0], &SeriesOptions::default()).unwrap();
        let csv = series_csv(std::slice::from_ref(&s));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "sample,time_s,time_h,m_tilde,ratio,fitted_ratio");
        assert!(
            lines[2].starts_with("\"b,1\",3600.0,1.0,1.0,0.5,0.5") || lines[2].starts_with("\"b,1\",3600.0,1.0,1.0,0.5,0.4999"),
            "{}",
            lines[2]
        );
        let f = fits_csv(&[s]);
        assert!(f.lines().nth(1).unwrap().starts_with("\"b,1\",m_tilde,through_origin,"), "{f}");
    }
}
