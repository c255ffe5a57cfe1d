//! Combining density maps and passing them through transfer curves.
//!
//! Every input value is first sanitised to [0, 1] (NaN → 0), so a misbehaving user map cannot
//! push a combination out of range.

use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::mapping::DensityMap;
use glam::DVec2;
use std::sync::Arc;

/// ρ clamped to [0, 1], NaN → 0.
#[inline]
pub fn sanitize(rho: f64) -> f64 {
    if rho.is_nan() {
        0.0
    } else {
        rho.clamp(0.0, 1.0)
    }
}

/// How [`Combine`] merges its inputs ρ₁ … ρₙ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CombineOp {
    /// max ρᵢ.
    Max,
    /// min ρᵢ.
    Min,
    /// min(1, Σ ρᵢ).
    Add,
    /// Π ρᵢ.
    Multiply,
    /// Σ wᵢ ρᵢ / Σ wᵢ (weights given to [`Combine::blend`]).
    Blend,
}

/// A combination of any number (≥ 1) of maps.
#[derive(Clone)]
pub struct Combine {
    op: CombineOp,
    maps: Vec<Arc<dyn DensityMap>>,
    /// Normalised to sum 1 (only for `Blend`).
    weights: Vec<f64>,
}

impl std::fmt::Debug for Combine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Combine").field("op", &self.op).field("maps", &self.maps.len()).field("weights", &self.weights).finish()
    }
}

impl Combine {
    /// `op` over `maps` (at least one). For `Blend` use [`Combine::blend`]; here it means
    /// equal weights.
    pub fn new(op: CombineOp, maps: Vec<Arc<dyn DensityMap>>) -> Result<Self> {
        if maps.is_empty() {
            return Err(Error::invalid("maps", "a combination needs at least one map, got 0"));
        }
        let n = maps.len();
        let weights = if op == CombineOp::Blend { vec![1.0 / n as f64; n] } else { Vec::new() };
        Ok(Combine { op, maps, weights })
    }
    pub fn max(maps: Vec<Arc<dyn DensityMap>>) -> Result<Self> {
        Combine::new(CombineOp::Max, maps)
    }
    pub fn min(maps: Vec<Arc<dyn DensityMap>>) -> Result<Self> {
        Combine::new(CombineOp::Min, maps)
    }
    pub fn add(maps: Vec<Arc<dyn DensityMap>>) -> Result<Self> {
        Combine::new(CombineOp::Add, maps)
    }
    pub fn multiply(maps: Vec<Arc<dyn DensityMap>>) -> Result<Self> {
        Combine::new(CombineOp::Multiply, maps)
    }
    /// Weighted blend: ρ = Σ wᵢ ρᵢ / Σ wᵢ. `weights[i]` ≥ 0 and finite, one per map, not all
    /// zero; they are normalised here.
    pub fn blend(maps: Vec<Arc<dyn DensityMap>>, weights: &[f64]) -> Result<Self> {
        if maps.is_empty() {
            return Err(Error::invalid("maps", "a blend needs at least one map, got 0"));
        }
        if weights.len() != maps.len() {
            return Err(Error::invalid("weights", format!("expected one weight per map ({}), got {}", maps.len(), weights.len())));
        }
        for (i, &w) in weights.iter().enumerate() {
            check_range(format_args!("weights[{i}]"), w, 0.0, f64::MAX)?;
        }
        let sum: f64 = weights.iter().sum();
        if !sum.is_finite() || sum <= 0.0 {
            return Err(Error::invalid("weights", format!("weights must not all be zero and must have a finite sum, got sum {sum}")));
        }
        Ok(Combine { op: CombineOp::Blend, maps, weights: weights.iter().map(|w| w / sum).collect() })
    }
    pub fn op(&self) -> CombineOp {
        self.op
    }
    /// Normalised blend weights (empty unless the op is `Blend`).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
}

impl DensityMap for Combine {
    fn density(&self, p: DVec2) -> f64 {
        let vals = self.maps.iter().map(|m| sanitize(m.density(p)));
        let r = match self.op {
            CombineOp::Max => vals.fold(0.0, f64::max),
            CombineOp::Min => vals.fold(1.0, f64::min),
            CombineOp::Add => vals.sum::<f64>(),
            CombineOp::Multiply => vals.product::<f64>(),
            CombineOp::Blend => vals.zip(&self.weights).map(|(v, w)| v * w).sum::<f64>(),
        };
        r.clamp(0.0, 1.0)
    }
}

/// A transfer curve ρ ↦ T(ρ), [0, 1] → [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub enum TransferCurve {
    /// T(ρ) = 1 − ρ.
    Invert,
    /// T(ρ) = ρ^γ, γ > 0 (γ < 1 brightens, γ > 1 darkens).
    Gamma(f64),
    /// T(ρ) = clamp(ρ, lo, hi), 0 ≤ lo ≤ hi ≤ 1.
    Clamp { lo: f64, hi: f64 },
    /// Piecewise-linear through points (xᵢ, yᵢ): x strictly increasing in [0, 1], y in [0, 1],
    /// at least 2 points; constant (y₀ or yₙ) below the first / above the last x. A calibration
    /// table, e.g. measured deposited fraction → wanted ρ.
    Table(Vec<(f64, f64)>),
}

impl TransferCurve {
    /// Checks the parameters; errors name `gamma`, `lo`, `hi`, `table[i].x` / `table[i].y`.
    pub fn validate(&self) -> Result<()> {
        match self {
            TransferCurve::Invert => {}
            TransferCurve::Gamma(g) => {
                check_positive("gamma", *g)?;
            }
            TransferCurve::Clamp { lo, hi } => {
                check_range("lo", *lo, 0.0, 1.0)?;
                check_range("hi", *hi, 0.0, 1.0)?;
                if lo > hi {
                    return Err(Error::invalid("lo", format!("must be <= hi ({hi}), got {lo}")));
                }
            }
            TransferCurve::Table(t) => {
                if t.len() < 2 {
                    return Err(Error::invalid("table", format!("needs at least 2 points, got {}", t.len())));
                }
                for (i, &(x, y)) in t.iter().enumerate() {
                    check_finite(format_args!("table[{i}].x"), x)?;
                    check_range(format_args!("table[{i}].x"), x, 0.0, 1.0)?;
                    check_range(format_args!("table[{i}].y"), y, 0.0, 1.0)?;
                    if i > 0 && x <= t[i - 1].0 {
                        return Err(Error::invalid(
                            format!("table[{i}].x"),
                            format!("x must be strictly increasing, got {x} after {}", t[i - 1].0),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// T(ρ) for ρ sanitised to [0, 1]. Call on a validated curve.
    pub fn apply(&self, rho: f64) -> f64 {
        let r = sanitize(rho);
        let out = match self {
            TransferCurve::Invert => 1.0 - r,
            TransferCurve::Gamma(g) => r.powf(*g),
            TransferCurve::Clamp { lo, hi } => r.clamp(*lo, *hi),
            TransferCurve::Table(t) => {
                let k = t.partition_point(|&(x, _)| x <= r);
                if k == 0 {
                    t[0].1
                } else if k == t.len() {
                    t[k - 1].1
                } else {
                    let ((x0, y0), (x1, y1)) = (t[k - 1], t[k]);
                    y0 + (r - x0) / (x1 - x0) * (y1 - y0)
                }
            }
        };
        sanitize(out)
    }
}

/// A map passed through a [`TransferCurve`]: ρ'(p) = T(ρ(p)).
#[derive(Clone)]
pub struct Transfer {
    map: Arc<dyn DensityMap>,
    curve: TransferCurve,
}

impl std::fmt::Debug for Transfer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Transfer").field("curve", &self.curve).finish()
    }
}

impl Transfer {
    /// Validates `curve` ([`TransferCurve::validate`]).
    pub fn new(map: Arc<dyn DensityMap>, curve: TransferCurve) -> Result<Self> {
        curve.validate()?;
        Ok(Transfer { map, curve })
    }
    pub fn invert(map: Arc<dyn DensityMap>) -> Self {
        Transfer { map, curve: TransferCurve::Invert }
    }
    pub fn gamma(map: Arc<dyn DensityMap>, gamma: f64) -> Result<Self> {
        Transfer::new(map, TransferCurve::Gamma(gamma))
    }
    pub fn clamp(map: Arc<dyn DensityMap>, lo: f64, hi: f64) -> Result<Self> {
        Transfer::new(map, TransferCurve::Clamp { lo, hi })
    }
    pub fn table(map: Arc<dyn DensityMap>, points: Vec<(f64, f64)>) -> Result<Self> {
        Transfer::new(map, TransferCurve::Table(points))
    }
    pub fn curve(&self) -> &TransferCurve {
        &self.curve
    }
}

impl DensityMap for Transfer {
    fn density(&self, p: DVec2) -> f64 {
        self.curve.apply(self.map.density(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(v: f64) -> Arc<dyn DensityMap> {
        Arc::new(move |_p: DVec2| v)
    }
    fn at(m: &dyn DensityMap) -> f64 {
        m.density(DVec2::new(1.0, 2.0))
    }
    fn ramp() -> Arc<dyn DensityMap> {
        Arc::new(|p: DVec2| p.x)
    }

    #[test]
    fn combinators_hand_values() {
        let maps = || vec![c(0.2), c(0.5), c(0.8)];
        assert_eq!(at(&Combine::max(maps()).unwrap()), 0.8);
        assert_eq!(at(&Combine::min(maps()).unwrap()), 0.2);
        assert_eq!(at(&Combine::add(maps()).unwrap()), 1.0, "0.2 + 0.5 + 0.8 clamped");
        assert!((at(&Combine::add(vec![c(0.2), c(0.3)]).unwrap()) - 0.5).abs() < 1e-15);
        assert!((at(&Combine::multiply(maps()).unwrap()) - 0.08).abs() < 1e-15);
        let b = Combine::blend(maps(), &[1.0, 0.0, 3.0]).unwrap();
        assert_eq!(b.weights(), &[0.25, 0.0, 0.75]);
        assert!((at(&b) - (0.25 * 0.2 + 0.75 * 0.8)).abs() < 1e-15);
        assert!((at(&Combine::new(CombineOp::Blend, maps()).unwrap()) - 0.5).abs() < 1e-15);
        // Position-dependent and sanitised inputs.
        let m = Combine::max(vec![ramp(), c(0.4)]).unwrap();
        assert_eq!(m.density(DVec2::new(0.1, 0.0)), 0.4);
        assert_eq!(m.density(DVec2::new(0.7, 0.0)), 0.7);
        let bad: Arc<dyn DensityMap> = Arc::new(|_p: DVec2| f64::NAN);
        assert_eq!(at(&Combine::max(vec![bad.clone(), c(-3.0)]).unwrap()), 0.0);
        assert_eq!(at(&Combine::min(vec![c(7.0), c(0.6)]).unwrap()), 0.6);
        assert_eq!(at(&Combine::add(vec![bad, c(0.6)]).unwrap()), 0.6);
        assert_eq!(at(&Combine::multiply(vec![c(0.5)]).unwrap()), 0.5);
    }

    #[test]
    fn combinator_errors() {
        assert!(Combine::max(vec![]).unwrap_err().to_string().contains("maps"));
        assert!(Combine::blend(vec![], &[]).unwrap_err().to_string().contains("maps"));
        assert!(Combine::blend(vec![c(0.1), c(0.2)], &[0.0, 0.0]).unwrap_err().to_string().contains("all be zero"));
        assert!(Combine::blend(vec![c(0.1), c(0.2)], &[1.0, -1.0]).unwrap_err().to_string().contains("weights[1]"));
        assert!(Combine::blend(vec![c(0.1), c(0.2)], &[1.0, f64::NAN]).unwrap_err().to_string().contains("weights[1]"));
        assert!(Combine::blend(vec![c(0.1), c(0.2)], &[1.0]).unwrap_err().to_string().contains("got 1"));
        assert!(Combine::blend(vec![c(0.1), c(0.2)], &[f64::MAX, f64::MAX]).is_err(), "infinite sum");
    }

    #[test]
    fn transfers_hand_values() {
        assert!((at(&Transfer::invert(c(0.3))) - 0.7).abs() < 1e-15);
        assert!((at(&Transfer::gamma(c(0.25), 0.5).unwrap()) - 0.5).abs() < 1e-15);
        assert!((at(&Transfer::gamma(c(0.5), 2.0).unwrap()) - 0.25).abs() < 1e-15);
        assert_eq!(at(&Transfer::gamma(c(0.0), 0.5).unwrap()), 0.0);
        assert_eq!(at(&Transfer::clamp(c(0.1), 0.2, 0.9).unwrap()), 0.2);
        assert_eq!(at(&Transfer::clamp(c(0.95), 0.2, 0.9).unwrap()), 0.9);
        assert_eq!(at(&Transfer::clamp(c(0.5), 0.2, 0.9).unwrap()), 0.5);
        let t = Transfer::table(ramp(), vec![(0.2, 0.0), (0.6, 0.8), (1.0, 1.0)]).unwrap();
        let d = |x: f64| t.density(DVec2::new(x, 0.0));
        assert_eq!(d(0.0), 0.0, "below the first x");
        assert_eq!(d(0.2), 0.0);
        assert!((d(0.4) - 0.4).abs() < 1e-15);
        assert!((d(0.6) - 0.8).abs() < 1e-15);
        assert!((d(0.8) - 0.9).abs() < 1e-15);
        assert_eq!(d(1.0), 1.0);
        assert_eq!(d(5.0), 1.0, "input clamped to 1");
        assert_eq!(d(f64::NAN), 0.0, "NaN input reads as 0");
        let t = Transfer::table(ramp(), vec![(0.0, 1.0), (1.0, 0.0)]).unwrap();
        assert!((t.density(DVec2::new(0.25, 0.0)) - 0.75).abs() < 1e-15);
        // Chained: invert then gamma 2.
        let chain = Transfer::gamma(Arc::new(Transfer::invert(c(0.4))), 2.0).unwrap();
        assert!((at(&chain) - 0.36).abs() < 1e-15);
    }

    #[test]
    fn transfer_errors() {
        let e = |curve: TransferCurve| Transfer::new(c(0.5), curve).unwrap_err().to_string();
        assert!(e(TransferCurve::Gamma(0.0)).contains("gamma"));
        assert!(e(TransferCurve::Gamma(f64::NAN)).contains("gamma"));
        assert!(e(TransferCurve::Clamp { lo: 0.6, hi: 0.4 }).contains("lo"));
        assert!(e(TransferCurve::Clamp { lo: 0.0, hi: 1.5 }).contains("hi"));
        assert!(e(TransferCurve::Table(vec![(0.0, 0.0)])).contains("at least 2"));
        assert!(e(TransferCurve::Table(vec![(0.0, 0.0), (0.5, 0.5), (0.5, 0.7)])).contains("table[2].x"));
        assert!(e(TransferCurve::Table(vec![(0.0, 0.0), (0.7, 0.5), (0.5, 0.7)])).contains("strictly increasing"));
        assert!(e(TransferCurve::Table(vec![(-0.1, 0.0), (1.0, 1.0)])).contains("table[0].x"));
        assert!(e(TransferCurve::Table(vec![(0.0, 0.0), (1.0, 1.2)])).contains("table[1].y"));
        assert!(e(TransferCurve::Table(vec![(0.0, 0.0), (f64::NAN, 1.0)])).contains("table[1].x"));
    }
}
