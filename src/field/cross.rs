//! Smoothed per-vertex cross field on a mesh (docs/pipeline.md §4).
//!
//! Per vertex z_i = e^{4iθ_i}. We minimise
//!
//! E(z) = Σ_edges s |z_i − z_j|² + Σ_i c_i |z_i − z_i⁰|²
//!
//! with s = `smoothness` (uniform edge weights), z_i⁰ = e^{4iθ⁰_i} from the input field at the
//! vertex and c_i = `data_weight` · confidence_i. Boundary alignment replaces, at boundary
//! vertices, z⁰ by the boundary cross e^{4i(θ_tangent + offset)} and c_i by `weight` (soft), or
//! fixes z_i to it (hard, Dirichlet). The minimiser solves (L + C) z = C z⁰ (+ Dirichlet terms),
//! a real symmetric positive (semi-)definite system shared by the real and imaginary parts, so
//! the stacked 2·#V system is solved by one Jacobi-preconditioned conjugate-gradient run to a
//! relative residual ‖b − Az‖ / ‖b‖ ≤ `tolerance`. Then θ_i = arg(z_i)/4 and |z_i| is dropped
//! (kept in [`CrossField::magnitudes`]; small near singularities).
//!
//! Scale: with uniform weights the result decays from a data change over about
//! √(smoothness / data_weight) edges, whatever the edge length (graded meshes smooth over a
//! similar number of edges everywhere).

use super::topology::{singularities, FaceMesh, MeshTopology, Singularity};
use super::{clean_confidence, complex_to_cross, cross_to_complex, DirectionField};
use crate::error::{check_finite, check_range, Error, Result};
use crate::progress::Progress;
use glam::DVec2;
use rayon::prelude::*;

/// How boundary vertices are treated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundaryAlignment {
    /// Boundary vertices are ordinary vertices.
    Off,
    /// Boundary vertices are pulled towards the boundary cross with data weight `weight`
    /// (instead of the field's), > 0.
    Soft { weight: f64 },
    /// Boundary vertices are fixed to the boundary cross exactly.
    Hard,
}

/// Options of [`smooth_cross_field`]; `Default` + builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossFieldOptions {
    /// Edge weight s ≥ 0 (default 1).
    pub smoothness: f64,
    /// Data weight multiplying the field's confidence, ≥ 0 (default 0.1: ≈ 3 edges smoothing).
    pub data_weight: f64,
    /// Boundary treatment (default [`BoundaryAlignment::Off`]: the field is the designer's intent).
    pub boundary: BoundaryAlignment,
    /// Angle added to the boundary tangent before aligning, degrees (default 0; 45 makes the
    /// medial-graph strands run along the boundary).
    pub boundary_offset_deg: f64,
    /// Relative residual at which CG stops, in [1e-15, 1) (default 1e-8).
    pub tolerance: f64,
    /// CG iteration limit, ≥ 1 (default 10 000).
    pub max_iterations: u32,
}

impl Default for CrossFieldOptions {
    fn default() -> Self {
        CrossFieldOptions {
            smoothness: 1.0,
            data_weight: 0.1,
            boundary: BoundaryAlignment::Off,
            boundary_offset_deg: 0.0,
            tolerance: 1e-8,
            max_iterations: 10_000,
        }
    }
}

impl CrossFieldOptions {
    /// Sets [`CrossFieldOptions::smoothness`].
    pub fn smoothness(mut self, s: f64) -> Self {
        self.smoothness = s;
        self
    }
    /// Sets [`CrossFieldOptions::data_weight`].
    pub fn data_weight(mut self, w: f64) -> Self {
        self.data_weight = w;
        self
    }
    /// Sets [`CrossFieldOptions::boundary`].
    pub fn boundary_alignment(mut self, b: BoundaryAlignment) -> Self {
        self.boundary = b;
        self
    }
    /// Sets [`CrossFieldOptions::boundary_offset_deg`].
    pub fn boundary_offset_deg(mut self, deg: f64) -> Self {
        self.boundary_offset_deg = deg;
        self
    }
    /// Sets [`CrossFieldOptions::tolerance`].
    pub fn tolerance(mut self, t: f64) -> Self {
        self.tolerance = t;
        self
    }
    /// Sets [`CrossFieldOptions::max_iterations`].
    pub fn max_iterations(mut self, n: u32) -> Self {
        self.max_iterations = n;
        self
    }
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        check_range("smoothness", self.smoothness, 0.0, 1e12)?;
        check_range("data_weight", self.data_weight, 0.0, 1e12)?;
        if let BoundaryAlignment::Soft { weight } = self.boundary {
            check_range("boundary.weight", weight, f64::MIN_POSITIVE, 1e12)?;
        }
        check_finite("boundary_offset_deg", self.boundary_offset_deg)?;
        check_range("tolerance", self.tolerance, 1e-15, 1.0 - f64::EPSILON)?;
        if self.max_iterations == 0 {
            return Err(Error::out_of_range("max_iterations", 0.0, 1.0, u32::MAX as f64));
        }
        Ok(())
    }
}

/// A smoothed per-vertex cross field.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossField {
    /// Per vertex: θ_i = arg(z_i)/4 ∈ (−π/4, π/4], radians; #V. Where the solution vanished
    /// (|z_i| < 1e-12, e.g. an isolated vertex without data) the input angle is kept.
    pub angles_rad: Vec<f64>,
    /// Per vertex: |z_i| before normalisation, in [0, ~1]; #V. Small near singularities.
    pub magnitudes: Vec<f64>,
    /// Faces with a non-zero index (see [`singularities`]).
    pub singularities: Vec<Singularity>,
    /// CG iterations run.
    pub iterations: u32,
    /// Final relative residual ‖b − Az‖ / ‖b‖ (recomputed, not the recurrence's).
    pub residual: f64,
    /// Did the residual reach the tolerance within `max_iterations`?
    pub converged: bool,
}

/// Smooths `field` sampled at the vertices of `mesh` (see the module docs for the energy).
///
/// Inputs: `mesh` (validated here, see [`FaceMesh`]); `field` sampled at every vertex (in
/// parallel); `options` (validated). Progress is reported after each CG iteration; a `false`
/// from the callback returns `Err(Cancelled)`. Errors: invalid mesh or options, non-finite field
/// angles, or a problem with nothing to align to (all c_i = 0 and no boundary alignment).
/// Not converging within `max_iterations` is not an error: see [`CrossField::converged`].
pub fn smooth_cross_field(
    mesh: FaceMesh<'_>,
    field: &dyn DirectionField,
    options: &CrossFieldOptions,
    progress: &mut Progress,
) -> Result<CrossField> {
    options.validate()?;
    let n = mesh.vertex_count();
    let samples: Vec<(f64, f64)> =
        mesh.positions.par_iter().map(|&p| (field.angle_rad(p), clean_confidence(field.confidence(p)))).collect();
    if let Some(i) = samples.iter().position(|s| !s.0.is_finite()) {
        return Err(Error::NonFinite { argument: format!("field angle at vertex {i}"), value: samples[i].0 });
    }
    // A constant cross with positive confidence and no boundary term is its own smoothing: the
    // Laplacian of a constant is 0, so (L + C) z = C z⁰ holds with z = z⁰ exactly, and a
    // constant field has no singularities. The mesh is still validated.
    if options.boundary == BoundaryAlignment::Off && options.data_weight > 0.0 && n > 0 {
        let z0 = cross_to_complex(samples[0].0);
        if samples.par_iter().all(|s| cross_to_complex(s.0) == z0 && s.1 > 0.0) {
            mesh.validate()?;
            return Ok(CrossField {
                angles_rad: vec![complex_to_cross(z0); n],
                magnitudes: vec![z0.length(); n],
                singularities: Vec::new(),
                iterations: 0,
                residual: 0.0,
                converged: true,
            });
        }
    }
    let topo = MeshTopology::build(mesh)?;
    let offset = options.boundary_offset_deg.to_radians();
    let mut target = vec![DVec2::ZERO; n];
    let mut c = vec![0.0; n];
    let mut fixed = vec![false; n];
    for v in 0..n {
        let (theta, conf) = samples[v];
        target[v] = cross_to_complex(theta);
        c[v] = options.data_weight * conf;
        if let Some(t) = topo.boundary_tangent_rad[v] {
            match options.boundary {
                BoundaryAlignment::Off => {}
                BoundaryAlignment::Soft { weight } => {
                    target[v] = cross_to_complex(t + offset);
                    c[v] = weight;
                }
                BoundaryAlignment::Hard => {
                    target[v] = cross_to_complex(t + offset);
                    fixed[v] = true;
                }
            }
        }
    }
    let system = System::new(n, &topo.edges, options.smoothness, &c, &fixed);
    // Right-hand side: C z⁰ on free rows (+ s z_b for each fixed neighbour), z_b on fixed rows.
    let mut b: Vec<DVec2> = (0..n).map(|v| if fixed[v] { target[v] } else { c[v] * target[v] }).collect();
    for &[i, j] in &topo.edges {
        let (i, j) = (i as usize, j as usize);
        if fixed[j] && !fixed[i] {
            b[i] += options.smoothness * target[j];
        }
        if fixed[i] && !fixed[j] {
            b[j] += options.smoothness * target[i];
        }
    }
    let bnorm = norm(&b);
    if bnorm.is_nan() || bnorm <= 0.0 {
        return Err(Error::invalid(
            "field",
            "nothing to align to: the field's confidence times data_weight is 0 at every vertex and boundary alignment is off",
        ));
    }
    let mut z = target.clone();
    let (iterations, converged) = system.solve_pcg(&b, &mut z, options.tolerance, options.max_iterations, progress)?;
    let mut r = vec![DVec2::ZERO; n];
    system.apply(&z, &mut r);
    let residual = (b.iter().zip(&r).map(|(b, r)| (*b - *r).length_squared()).sum::<f64>()).sqrt() / bnorm;
    let magnitudes: Vec<f64> = z.iter().map(|z| z.length()).collect();
    let angles_rad: Vec<f64> =
        (0..n).map(|v| if magnitudes[v] < 1e-12 || !magnitudes[v].is_finite() { samples[v].0 } else { complex_to_cross(z[v]) }).collect();
    let singularities = singularities(mesh, &angles_rad)?;
    Ok(CrossField { angles_rad, magnitudes, singularities, iterations, residual, converged })
}

fn norm(v: &[DVec2]) -> f64 {
    v.iter().map(|x| x.length_squared()).sum::<f64>().sqrt()
}

fn dot(a: &[DVec2], b: &[DVec2]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x.dot(*y)).sum()
}

/// The matrix A = L + C restricted to free vertices, identity on fixed ones.
struct System {
    diag: Vec<f64>,
    /// Free–free edges only.
    edges: Vec<[u32; 2]>,
    weight: f64,
}

impl System {
    fn new(n: usize, edges: &[[u32; 2]], weight: f64, c: &[f64], fixed: &[bool]) -> Self {
        let mut diag: Vec<f64> = (0..n).map(|v| if fixed[v] { 1.0 } else { c[v] }).collect();
        let mut free_edges = Vec::with_capacity(edges.len());
        for &[i, j] in edges {
            let (iu, ju) = (i as usize, j as usize);
            if !fixed[iu] {
                diag[iu] += weight;
            }
            if !fixed[ju] {
                diag[ju] += weight;
            }
            if !fixed[iu] && !fixed[ju] {
                free_edges.push([i, j]);
            }
        }
        System { diag, edges: free_edges, weight }
    }

    fn apply(&self, x: &[DVec2], y: &mut [DVec2]) {
        for (v, yv) in y.iter_mut().enumerate() {
            *yv = self.diag[v] * x[v];
        }
        for &[i, j] in &self.edges {
            let (i, j) = (i as usize, j as usize);
            y[i] -= self.weight * x[j];
            y[j] -= self.weight * x[i];
        }
    }

    /// Jacobi-preconditioned CG from the initial guess in `x`. Returns (iterations, converged).
    fn solve_pcg(&self, b: &[DVec2], x: &mut [DVec2], tol: f64, max_iter: u32, progress: &mut Progress) -> Result<(u32, bool)> {
        let n = b.len();
        let inv: Vec<f64> = self.diag.iter().map(|&d| if d > 0.0 { 1.0 / d } else { 0.0 }).collect();
        let bnorm = norm(b);
        let mut r = vec![DVec2::ZERO; n];
        self.apply(x, &mut r);
        for (rv, bv) in r.iter_mut().zip(b) {
            *rv = *bv - *rv;
        }
        let r0 = norm(&r);
        if r0 <= tol * bnorm {
            return Ok((0, true));
        }
        let mut zv: Vec<DVec2> = r.iter().zip(&inv).map(|(r, m)| *m * *r).collect();
        let mut p = zv.clone();
        let mut ap = vec![DVec2::ZERO; n];
        let mut rz = dot(&r, &zv);
        let goal = (r0 / (tol * bnorm)).ln().max(1e-300);
        for it in 1..=max_iter {
            self.apply(&p, &mut ap);
            let pap = dot(&p, &ap);
            if pap.is_nan() || pap <= 0.0 {
                // Converged in exact arithmetic (or only the null space of a singular component left).
                return Ok((it - 1, norm(&r) <= tol * bnorm));
            }
            let alpha = rz / pap;
            for k in 0..n {
                x[k] += alpha * p[k];
                r[k] -= alpha * ap[k];
            }
            let rn = norm(&r);
            let frac = ((r0 / rn.max(1e-300)).ln() / goal).max(it as f64 / max_iter as f64);
            progress.report(frac)?;
            if rn <= tol * bnorm {
                return Ok((it, true));
            }
            for k in 0..n {
                zv[k] = inv[k] * r[k];
            }
            let rz_new = dot(&r, &zv);
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..n {
                p[k] = zv[k] + beta * p[k];
            }
        }
        Ok((max_iter, false))
    }
}
