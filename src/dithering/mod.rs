//! Stage 2 — dithering: from material density to points (docs/pipeline.md §2).
//!
//! [`dither`] turns the material density L(x) (path length per area, 1/mm) of a
//! [`MaterialDensity`] into a point set whose local density n(x) (points/mm²) is what the chosen
//! mesh needs for its edges to be the toolpath:
//!
//! | [`MeshKind`]   | mesh                                   | n(x)          |
//! |----------------|----------------------------------------|---------------|
//! | `Quad`         | square grid of edge a: n = 1/a², L = 2/a | L²/4          |
//! | `Triangle`     | equilateral, edge a: L = 2√3/a          | L²/(6√3)      |
//! | `QuadMedial`   | quads of edge h = √2·s whose medial graph is the path at bead spacing s (L = 2/s) | L²/8 |
//!
//! The count mode ([`CountMode`]) may rescale n: `Count(N)` scales n so ∫n dA = N;
//! `MaterialBudget(B)` scales L so ∫L dA = B mm (so n by the square of that factor).
//! The n actually targeted is returned in [`Stipple::density`] ([`TargetDensity`]).
//!
//! Samplers ([`Method`]): weighted Linde–Buzo–Gray (default, density-exact), weighted Lloyd
//! (Secord; fed w = n² because a CVT concentrates points as w^(1/2)), variable-radius Poisson disk
//! (Bridson), and serpentine Floyd–Steinberg error diffusion (the paper-style baseline).
//!
//! Invariants of every output: no point outside the shape or in a hole; every point keeps a
//! clearance of `boundary_clearance · d(x)` from the boundary, d(x) = 1/√n(x) the local point
//! spacing, so that the boundary resampled at the local spacing by the triangulation stage does
//! not make slivers against interior points. Same inputs and seed → the same points bit for bit
//! (all parallel reductions are collected in a fixed order).
//!
//! Limits: at most [`MAX_POINTS`] points; a target ∫n dA above it is an `OutOfRange` error.

mod domain;
mod floyd_steinberg;
mod lbg;
mod lloyd;
mod poisson;
mod voronoi;

pub use poisson::{calibrate as poisson_constant, MAX_GRID_CELLS as POISSON_MAX_GRID_CELLS};
pub use voronoi::voronoi_cell_areas;

use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::mapping::MaterialDensity;
use crate::progress::Progress;
use crate::shape::TargetShape;
use glam::DVec2;

/// Most points [`dither`] will produce (and the most a target ∫n dA may ask for).
pub const MAX_POINTS: usize = 10_000_000;
/// Most pixels of a Floyd–Steinberg raster.
pub const MAX_RASTER_PIXELS: usize = 200_000_000;

/// Which sampler turns n(x) into points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Weighted Linde–Buzo–Gray stippling (Deussen, Spicker, Zheng 2017): n ∝ target exactly.
    #[default]
    Lbg,
    /// Weighted Lloyd / Secord 2002 with weight w = n² (CVT gives n ∝ w^(1/2)).
    Lloyd,
    /// Variable-radius Poisson disk (Bridson 2007 style), r(x) = √(c / n(x)).
    PoissonDisk,
    /// Serpentine Floyd–Steinberg error diffusion on a raster; points at pixel centres.
    FloydSteinberg,
}

/// Which mesh the points are for; fixes n(x) from L(x) (see the module table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MeshKind {
    /// Square grid of edge a: n = 1/a², L = 2/a → n = L²/4.
    #[default]
    Quad,
    /// Equilateral triangles of edge a: n = 2/(√3 a²), L = 2√3/a → n = L²/(6√3).
    Triangle,
    /// Quads of edge h = √2·s whose medial graph (strands at 45°, spacing s, L = 2/s) is the path:
    /// n = 1/h² = L²/8.
    QuadMedial,
}

impl MeshKind {
    /// n / L² for this mesh.
    pub fn factor(self) -> f64 {
        match self {
            MeshKind::Quad => 0.25,
            MeshKind::Triangle => 1.0 / (6.0 * 3f64.sqrt()),
            MeshKind::QuadMedial => 0.125,
        }
    }
    /// Point spacing d = 1/√n (mm) this mesh needs where the material density is
    /// `length_density` (L, 1/mm): d = 1 / (√factor · L), unscaled by any count mode (infinite
    /// for L = 0). [`TargetDensity::spacing`] is the same with the count mode's scale applied.
    pub fn point_spacing(self, length_density: f64) -> f64 {
        1.0 / (self.factor().sqrt() * length_density)
    }
}

/// How many points: straight from L, a fixed count, or a material budget.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CountMode {
    /// n(x) = factor · L(x)², unscaled.
    #[default]
    FromSpacing,
    /// Scale n so ∫n dA = N (1 ≤ N ≤ MAX_POINTS).
    Count(usize),
    /// Scale L so ∫L dA = budget (mm of path); n scales by the square of that factor.
    MaterialBudget(f64),
}

/// Default `boundary_clearance`: points stay 0.3 local spacings inside the boundary.
pub const DEFAULT_BOUNDARY_CLEARANCE: f64 = 0.3;

/// Options of [`dither`]. `Default` plus builder methods of the same names as the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct DitherOptions {
    pub method: Method,
    /// Seed of the ChaCha8 stream every random choice is drawn from.
    pub seed: u64,
    pub mesh: MeshKind,
    pub count: CountMode,
    /// Minimum distance of a point from the boundary, as a fraction of the local point spacing
    /// d(x) = 1/√n(x); in [0, 0.9]. Default 0.3 (a centroidal cell at a straight edge naturally
    /// sits ≈ 0.5·d inside, so the constraint binds only where a sampler would crowd the edge).
    pub boundary_clearance: f64,
    /// LBG hysteresis h at iteration 0: split above (1 + h/2), remove below (1 − h/2) points' worth; in (0, 2).
    /// Default 0.4: measured on the ramp test, h₀ = 0.6 leaves regional mass bias (exponent 0.95–0.98),
    /// 0.4 gives |b − 1| ≤ 0.01 in 15–16 iterations, 0.3 the same in ~20.
    pub lbg_hysteresis: f64,
    /// Added to h every iteration (≥ 0): the widening band is what guarantees termination.
    pub lbg_hysteresis_step: f64,
    /// Cap on LBG split/remove iterations (≥ 1).
    pub lbg_max_iterations: usize,
    /// Weighted Lloyd iterations (≥ 1).
    pub lloyd_iterations: usize,
    /// Poisson disk: candidate attempts per active point (≥ 1).
    pub poisson_attempts: usize,
    /// Floyd–Steinberg raster pitch, mm; `None` = the densest point spacing 1/√max n.
    pub fs_pitch: Option<f64>,
    /// Floyd–Steinberg: seeded uniform offset of each point within ±jitter·pitch/2 per axis; in [0, 1].
    pub fs_jitter: f64,
}

impl Default for DitherOptions {
    fn default() -> Self {
        DitherOptions {
            method: Method::Lbg,
            seed: 0,
            mesh: MeshKind::Quad,
            count: CountMode::FromSpacing,
            boundary_clearance: DEFAULT_BOUNDARY_CLEARANCE,
            lbg_hysteresis: 0.4,
            lbg_hysteresis_step: 0.02,
            lbg_max_iterations: 60,
            lloyd_iterations: 50,
            poisson_attempts: 30,
            fs_pitch: None,
            fs_jitter: 0.0,
        }
    }
}

macro_rules! builder {
    ($($name:ident : $t:ty),* $(,)?) => {
        impl DitherOptions {
            $(
                #[doc = concat!("Sets `", stringify!($name), "`.")]
                pub fn $name(mut self, value: $t) -> Self {
                    self.$name = value;
                    self
                }
            )*
        }
    };
}
builder!(method: Method, seed: u64, mesh: MeshKind, count: CountMode, boundary_clearance: f64, lbg_hysteresis: f64,
    lbg_hysteresis_step: f64, lbg_max_iterations: usize, lloyd_iterations: usize, poisson_attempts: usize,
    fs_pitch: Option<f64>, fs_jitter: f64);

impl DitherOptions {
    /// Checks every field; errors name the field and the value.
    pub fn validate(&self) -> Result<()> {
        check_range("boundary_clearance", self.boundary_clearance, 0.0, 0.9)?;
        check_finite("lbg_hysteresis", self.lbg_hysteresis)?;
        if !(self.lbg_hysteresis > 0.0 && self.lbg_hysteresis < 2.0) {
            return Err(Error::out_of_range("lbg_hysteresis", self.lbg_hysteresis, 0.0, 2.0));
        }
        check_range("lbg_hysteresis_step", self.lbg_hysteresis_step, 0.0, 1.0)?;
        let iters = |name: &str, v: usize| {
            if v == 0 || v > 100_000 {
                Err(Error::out_of_range(name, v as f64, 1.0, 100_000.0))
            } else {
                Ok(())
            }
        };
        iters("lbg_max_iterations", self.lbg_max_iterations)?;
        iters("lloyd_iterations", self.lloyd_iterations)?;
        iters("poisson_attempts", self.poisson_attempts)?;
        if let Some(p) = self.fs_pitch {
            check_positive("fs_pitch", p)?;
        }
        check_range("fs_jitter", self.fs_jitter, 0.0, 1.0)?;
        match self.count {
            CountMode::FromSpacing => {}
            CountMode::Count(n) => {
                if n == 0 || n > MAX_POINTS {
                    return Err(Error::out_of_range("count", n as f64, 1.0, MAX_POINTS as f64));
                }
            }
            CountMode::MaterialBudget(b) => {
                check_positive("material_budget", b)?;
            }
        }
        Ok(())
    }
}

/// The point density a [`Stipple`] was sampled for: n(x) = factor · (scale · L(x))² inside the
/// shape, 0 outside. Cheap to clone; later stages and tests evaluate it.
#[derive(Debug, Clone)]
pub struct TargetDensity {
    shape: TargetShape,
    material: MaterialDensity,
    mesh: MeshKind,
    length_scale: f64,
}

impl TargetDensity {
    /// n(p), points/mm², 0 outside the shape or in a hole.
    pub fn point_density(&self, p: DVec2) -> f64 {
        if self.shape.contains(p) {
            self.point_density_unmasked(p)
        } else {
            0.0
        }
    }
    /// n(p) ignoring the shape (the formula extended to the plane).
    pub fn point_density_unmasked(&self, p: DVec2) -> f64 {
        let l = self.length_scale * self.material.length_density(p);
        self.mesh.factor() * l * l
    }
    /// The scaled material density L(p), 1/mm (unmasked).
    pub fn length_density(&self, p: DVec2) -> f64 {
        self.length_scale * self.material.length_density(p)
    }
    /// Local point spacing d(p) = 1/√n(p), mm (unmasked).
    pub fn spacing(&self, p: DVec2) -> f64 {
        1.0 / self.point_density_unmasked(p).sqrt()
    }
    /// Factor applied to L by the count mode (1 for `FromSpacing`).
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }
    /// The mesh kind that fixed n from L.
    pub fn mesh(&self) -> MeshKind {
        self.mesh
    }
    /// The shape the density lives on.
    pub fn shape(&self) -> &TargetShape {
        &self.shape
    }
}

/// Output of [`dither`].
#[derive(Debug, Clone)]
pub struct Stipple {
    /// The points, mm; all inside the shape, outside holes, clear of the boundary.
    pub points: Vec<DVec2>,
    /// ∫n dA over the shape (quadrature), the number of points asked for.
    pub target_count: f64,
    /// The count the sampler aimed at: N for `Count(N)`, else round(∫n dA).
    pub requested_count: usize,
    /// `points.len()`.
    pub achieved_count: usize,
    pub method: Method,
    /// Iterations run (LBG: Voronoi passes, i.e. split/remove rounds including the converged one,
    /// plus relaxation, the last of which covers only part of the sites from 10⁵ points on;
    /// Lloyd rounds, Poisson reruns, 1 for FS).
    pub iterations: usize,
    /// LBG: stopped because (almost) no cell split or was removed — at most 10⁻⁴ of them (2·10⁻³ from 10⁵ points on), so none
    /// below 10⁴ points (false = hit the cap). Others: true.
    pub converged: bool,
    /// The point density sampled for.
    pub density: TargetDensity,
}

/// Stage 2 entry: samples points whose density follows n(x) from `material` on `shape`.
///
/// Inputs: `shape` (mm), `material` (L in 1/mm), `options` (validated first), `progress`
/// (reported between iterations; a `false` from the callback gives `Err(Cancelled)`).
/// Output: a [`Stipple`]. Errors: bad options (named field), a target count above
/// [`MAX_POINTS`] (`OutOfRange` on `target point count`), a raster above [`MAX_RASTER_PIXELS`].
pub fn dither(shape: &TargetShape, material: &MaterialDensity, options: &DitherOptions, progress: &mut Progress) -> Result<Stipple> {
    options.validate()?;
    let base = TargetDensity { shape: shape.clone(), material: material.clone(), mesh: options.mesh, length_scale: 1.0 };
    let quad = domain::Quadrature::new(&base)?;
    let length_scale = match options.count {
        CountMode::FromSpacing => 1.0,
        CountMode::Count(n) => (n as f64 / quad.integral_n).sqrt(),
        CountMode::MaterialBudget(b) => b / quad.integral_l,
    };
    check_finite("length scale from count mode", length_scale)?;
    let target_count = quad.integral_n * length_scale * length_scale;
    if !(target_count <= MAX_POINTS as f64) {
        return Err(Error::out_of_range("target point count", target_count, 1.0, MAX_POINTS as f64));
    }
    let requested_count = match options.count {
        CountMode::Count(n) => n,
        _ => (target_count.round() as usize).max(1),
    };
    let density = TargetDensity { length_scale, ..base };
    let dom = domain::Domain::new(&density, options.boundary_clearance, &quad);
    progress.report(0.0)?;
    let (points, iterations, converged) = match options.method {
        Method::Lbg => lbg::run(&dom, options, requested_count, progress)?,
        Method::Lloyd => lloyd::run(&dom, options, requested_count, progress)?,
        Method::PoissonDisk => poisson::run(&dom, options, requested_count, progress)?,
        Method::FloydSteinberg => floyd_steinberg::run(&dom, options, progress)?,
    };
    if points.len() > MAX_POINTS {
        return Err(Error::out_of_range("achieved point count", points.len() as f64, 0.0, MAX_POINTS as f64));
    }
    progress.report(1.0)?;
    Ok(Stipple {
        achieved_count: points.len(),
        points,
        target_count,
        requested_count,
        method: options.method,
        iterations,
        converged,
        density,
    })
}
