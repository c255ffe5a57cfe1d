//! Stage 4b — alignment (docs/pipeline.md §4): move the vertices of a triangle mesh and flip its edges
//! so that its edges run along a cross field, keeping the shape, the boundary and the spacing.
//!
//! [`align`] iterates, after Lai, Kobbelt and Hu (2008):
//!
//! 1. **Relocation** (Jacobi: every proposal reads the previous iteration's positions, computed in
//!    parallel; all moves are then applied at once, see the guarantees). At vertex v with cross
//!    angle θ (the field at v's starting position, carried by v), frame
//!    x ∥ d1 = (cos θ, sin θ), y ∥ d2 = d1⊥; q1..q4 are the neighbours whose directions are closest
//!    to +d1, +d2, −d1, −d2, in local coordinates (x_k, y_k). Along x:
//!    collinearity x′ = (|y4|x2 + |y2|x4)/(|y2| + |y4|) (v onto the segment q2q4), snap
//!    x″ = the one of x2, x4 of smaller |x| (edge v q2 or v q4 exactly ∥ d2), spacing x‴ between
//!    q3 and q1; Δx = λ(αx′ + (1 − α − β)x″ + βx‴); y likewise with the roles of the axes swapped.
//!    α falls linearly from `alpha_start` to 0 over the first half of the iterations, β rises from
//!    0 to `beta_end` over the second half (§4: λ = ½, α 0.3 → 0, then β → 0.2). A term whose
//!    neighbours are missing (no neighbour in that half-plane) contributes 0.
//!    - [`RelocationRule::Lkh`]: x‴ = (x1 + x3)/2, the §4 rule verbatim.
//!    - [`RelocationRule::SpacingWeighted`] (default): x‴ splits [x3, x1] in the ratio of the
//!      target spacing s at the two edges (s3 : s1), so a graded spacing is kept instead of pulled
//!      towards uniform; identical to `Lkh` where the spacing is uniform.
//!    - [`RelocationRule::Lattice`] (the pipeline's): every neighbour q's offset q − v, in the
//!      frame and in units of h = (s_v + s_q)/2, is rounded to the nearest vector of the square
//!      lattice — (±1, 0), (0, ±1) (quad sides) or (±1, ±1) (diagonals, which the quad stage
//!      removes) — and v moves by λ towards the mean of the positions those offsets ask for
//!      (diagonal neighbours weigh ½). The §4 rule only looks at the four neighbours nearest the
//!      axes and moves each coordinate separately; on a uniform 150 mm square it left a wavy
//!      lattice with ~10 % leftover triangles after greedy pairing. This rule asks for the whole
//!      square-lattice neighbourhood (sides s, diagonals s√2) at once.
//! 0. **Lattice remeshing** (`remesh`, the pipeline's default; before the iterations). Relocation
//!    alone cannot fix what the point count gets wrong: the dithering places ∫n dA points and the
//!    triangulation adds the boundary on top (on the uniform square, ~5 % more interior points
//!    than lattice nodes), and blue-noise points anneal into a lattice with dislocations that
//!    moves and flips do not remove. So, after Jakob et al. 2015 (Instant Meshes), a position
//!    field is computed: every vertex gets a lattice origin (propagated breadth-first from a shape
//!    corner, then `position_sweeps` Jacobi sweeps of their smoothing), the lattice of pitch
//!    s(x) and the cross field's orientation. Each interior vertex moves to the lattice node
//!    nearest to it; a vertex whose node another vertex already took (within ½ s) is merged
//!    into it, one whose node lies within ½ s of the boundary is dropped (the boundary vertices
//!    stand for that row), and empty nodes (no vertex within ¾ s) next to taken ones are filled,
//!    breadth first. Boundary vertices are kept. The result is re-triangulated (constrained
//!    Delaunay, the boundary loops as constraints) and then relaxed and flipped as above — the
//!    "collapse, split, flip, relocate" of Lai, Kobbelt and Hu done globally. The vertex count
//!    changes ([`AlignReport::vertices_merged`], `vertices_dropped`, `vertices_added`); on
//!    graded maps the count stays within a few % of the input's and the fidelity to L(x)
//!    improves (paper samples at 1.5–6 mm: relative L1 at 10 mm cells 0.064–0.069 → 0.05–0.06).
//!    Measured on the uniform 150 mm square (medial pattern, greedy): field at 45° (lattice
//!    parallel to the sides) 92.6 % → 99.2 % merged, toolpath δ 7.8° → 1.2°; field at 30°
//!    93.0 % → 98.0 %, 8.9° → 1.8°.
//! 2. **Flips** (sequential, triangle index order): an interior edge is flipped when that lowers
//!    the summed deviation δ of the two triangles' edges — the four outer edges do not change, so
//!    this is δ(new diagonal) < δ(old diagonal) − `flip_min_gain_deg` — and both new triangles
//!    are strictly counter-clockwise by the exact orientation test (a strictly convex quad, so the
//!    new edge cannot already exist in a planar mesh).
//!
//! Every vertex carries its cross (sampled once where it starts; a lattice node takes its source
//! vertex's) and its target spacing; an edge is measured against the blend of its two ends'
//! crosses (linear in e^{4iθ}, i.e. the field at the midpoint to first order). Flips: after a
//! lattice remesh the connectivity is already Delaunay on lattice nodes, so one flip pass runs
//! after the last round; otherwise one per round, over the triangles at vertices that moved.
//!
//! Guarantees: no triangle inverts or degenerates (all moves are applied together; a triangle
//! that is not strictly CCW by the exact test, or falls below `min_quality` and below its own
//! quality before the round, sends each of its moving vertices back to ½, ¼, ⅛ of its step and
//! then to where it was, until no triangle is bad — a triangle whose vertices are all back is
//! the old one, so this ends); boundary vertices
//! slide along their mesh boundary segment only and are snapped back onto the shape's ring
//! ([`TargetShape::closest_boundary_point`]), never past their boundary neighbours; vertices on a
//! shape corner, where the mesh boundary turns, or not on the shape's boundary stay fixed.
//! Deterministic for given inputs (independent of the rayon thread count: parallel work is
//! collected in index order).
//!
//! Units: mm; angles in radians unless the name says `_deg`.

use crate::error::{check_range, Error, Result};
use crate::field::{singularities, smooth_cross_field, CrossFieldOptions, DirectionField, PolyMeshFaces, Singularity};
use crate::mesh::{PolyMesh, NONE};
use crate::progress::Progress;
use crate::shape::{orient, TargetShape};
use glam::DVec2;
use rayon::prelude::*;

mod lattice;

/// Which field the mesh is aligned to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldSmoothing {
    /// Align to the given field exactly as it is (singularities are then those of the field
    /// sampled at the input vertices).
    AsIs,
    /// Smooth the field at the input vertices first ([`smooth_cross_field`]) and align to the
    /// result (each vertex carries its smoothed cross; an edge is measured against the blend of
    /// its ends', linear in e^{4iθ}).
    Smooth(CrossFieldOptions),
}

/// The spacing term of the relocation rule (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RelocationRule {
    /// docs/pipeline.md §4 verbatim: x‴ = (x1 + x3)/2.
    Lkh,
    /// x‴ splits [x3, x1] in the ratio of the target spacings at the two edges (default).
    #[default]
    SpacingWeighted,
    /// Square-lattice rule (see the module docs): every neighbour's offset is rounded to the
    /// nearest vector of the local square lattice (sides s, diagonals s√2) and v moves towards
    /// the mean of the positions those offsets ask for. Ignores α and β.
    Lattice,
}

/// Options of [`align`]. `Default` + builder methods named like the fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignOptions {
    /// Relocation + flip rounds, in [0, 10 000] (default 30).
    pub iterations: usize,
    /// Step λ ∈ (0, 1] (default 0.5).
    pub lambda: f64,
    /// Collinearity weight α at the first iteration, in [0, 1]; falls to 0 by mid-run (default 0.3).
    pub alpha_start: f64,
    /// Spacing weight β during the first half, in [0, 1] (default 0.2; §4 has 0: measured on a
    /// 3000-point LBG square, 0.2 keeps the same alignment, lowers the spacing error 0.19 → 0.18
    /// and the rejected moves from ~900 to ~1).
    pub beta_start: f64,
    /// Spacing weight β at the last iteration, in [0, 1]; moves linearly from `beta_start` over
    /// the second half (default 0.2). α + β ≤ 1 at every iteration.
    pub beta_end: f64,
    /// Run the flip pass after each relocation (default true).
    pub flips: bool,
    /// Least drop of δ, degrees in [0, 45], for a flip (default 0.5°; stops flip ping-pong).
    pub flip_min_gain_deg: f64,
    /// A flip may not create an edge longer than both the old edge and this many target
    /// spacings, in [1, 100] (default √2: the diagonal of a target-size square).
    pub flip_max_length: f64,
    /// Triangle quality floor q = 4√3·A / Σℓ² (1 equilateral, 0.87 right isosceles), in [0, 1):
    /// no move or flip may leave a triangle below it unless it was already lower (default 0.1).
    pub min_quality: f64,
    /// Spacing term of the rule (default [`RelocationRule::SpacingWeighted`]).
    pub rule: RelocationRule,
    /// Field used (default: smoothed with `CrossFieldOptions::default()`).
    pub field: FieldSmoothing,
    /// Histogram bins over [0°, 45°], in [1, 4096] (default 9: 5° bins).
    pub histogram_bins: usize,
    /// Lattice remeshing before the iterations (default false; see the module docs): interior
    /// vertices are replaced by the nodes of a field-aligned square lattice of pitch
    /// `target_spacing`, so the vertex count and indices change.
    pub remesh: bool,
    /// Position-field smoothing sweeps of the lattice remeshing, in [0, 10 000] (default 4;
    /// measured on the paper's graded samples: 0 sweeps leave 5–7 % more of the pattern's δ,
    /// 2, 4 and 8 sweeps give the same within ±0.2°).
    pub position_sweeps: usize,
}

impl Default for AlignOptions {
    fn default() -> Self {
        AlignOptions {
            iterations: 30,
            lambda: 0.5,
            alpha_start: 0.3,
            beta_start: 0.2,
            beta_end: 0.2,
            flips: true,
            flip_min_gain_deg: 0.5,
            flip_max_length: std::f64::consts::SQRT_2,
            min_quality: 0.1,
            rule: RelocationRule::SpacingWeighted,
            field: FieldSmoothing::Smooth(CrossFieldOptions::default()),
            histogram_bins: 9,
            remesh: false,
            position_sweeps: 4,
        }
    }
}

macro_rules! builder {
    ($($name:ident : $t:ty),* $(,)?) => {
        impl AlignOptions {
            $(
                #[doc = concat!("Sets [`AlignOptions::", stringify!($name), "`].")]
                pub fn $name(mut self, value: $t) -> Self {
                    self.$name = value;
                    self
                }
            )*
        }
    };
}
builder!(iterations: usize, lambda: f64, alpha_start: f64, beta_start: f64, beta_end: f64, flips: bool, flip_min_gain_deg: f64,
    flip_max_length: f64, min_quality: f64, rule: RelocationRule, field: FieldSmoothing, histogram_bins: usize, remesh: bool,
    position_sweeps: usize);

impl AlignOptions {
    /// Checks every field against its documented range; errors name the field.
    pub fn validate(&self) -> Result<()> {
        if self.iterations > 10_000 {
            return Err(Error::out_of_range("iterations", self.iterations as f64, 0.0, 10_000.0));
        }
        check_range("lambda", self.lambda, f64::MIN_POSITIVE, 1.0)?;
        check_range("alpha_start", self.alpha_start, 0.0, 1.0)?;
        check_range("beta_start", self.beta_start, 0.0, 1.0)?;
        check_range("beta_end", self.beta_end, 0.0, 1.0)?;
        if self.alpha_start + self.beta_start > 1.0 {
            return Err(Error::invalid(
                "beta_start",
                format!("alpha_start + beta_start must be <= 1, got {}", self.alpha_start + self.beta_start),
            ));
        }
        check_range("flip_min_gain_deg", self.flip_min_gain_deg, 0.0, 45.0)?;
        check_range("flip_max_length", self.flip_max_length, 1.0, 100.0)?;
        check_range("min_quality", self.min_quality, 0.0, 1.0 - f64::EPSILON)?;
        if self.position_sweeps > 10_000 {
            return Err(Error::out_of_range("position_sweeps", self.position_sweeps as f64, 0.0, 10_000.0));
        }
        if !(1..=4096).contains(&self.histogram_bins) {
            return Err(Error::out_of_range("histogram_bins", self.histogram_bins as f64, 1.0, 4096.0));
        }
        if let FieldSmoothing::Smooth(o) = &self.field {
            o.validate().map_err(|e| prefix_field(e, "field."))?;
        }
        Ok(())
    }

    /// (α, β) at iteration `i` of `n`.
    fn schedule(&self, i: usize, n: usize) -> (f64, f64) {
        let t = if n <= 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
        (self.alpha_start * (1.0 - 2.0 * t).max(0.0), self.beta_start + (self.beta_end - self.beta_start) * (2.0 * t - 1.0).max(0.0))
    }
}

fn prefix_field(e: Error, p: &str) -> Error {
    match e {
        Error::InvalidArgument { argument, message } => Error::InvalidArgument { argument: format!("{p}{argument}"), message },
        Error::NonFinite { argument, value } => Error::NonFinite { argument: format!("{p}{argument}"), value },
        Error::OutOfRange { argument, value, min, max } => Error::OutOfRange { argument: format!("{p}{argument}"), value, min, max },
        other => other,
    }
}

/// Edge statistics of a triangle mesh against a field and a target spacing.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeStats {
    /// Edges counted.
    pub edges: usize,
    /// Counts of δ (degrees) in `histogram_bins` equal bins over [0°, 45°].
    pub histogram_deg: Vec<u64>,
    /// Mean δ over all edges, degrees (random directions: 22.5°; a perfectly aligned triangle
    /// mesh — quads split by diagonals — still has 1/3 of its edges at 45°: 15°).
    pub mean_deviation_deg: f64,
    /// Length-weighted mean δ, degrees.
    pub length_weighted_mean_deviation_deg: f64,
    /// Mean over triangles of the mean δ of their two best-aligned edges, degrees: the edges that
    /// survive as quad sides (0 for a perfectly aligned mesh, ≈ 11° for random directions).
    pub mean_two_best_deviation_deg: f64,
    /// Fraction of edges with δ < 10°.
    pub fraction_below_10_deg: f64,
    /// Mean |ℓ / s(midpoint) − 1| over all edges (s = target spacing).
    pub spacing_error: f64,
    /// The same over edges with δ ≤ 22.5° only (the quad sides to be; diagonals excluded).
    pub spacing_error_arms: f64,
}

/// What [`align`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignReport {
    /// Edge statistics of the input mesh.
    pub before: EdgeStats,
    /// Edge statistics of the output mesh.
    pub after: EdgeStats,
    /// Edge flips performed.
    pub flips: usize,
    /// Iterations run.
    pub iterations: usize,
    /// Vertex moves dropped because every shortened step would invert or degrade a triangle.
    pub moves_rejected: usize,
    /// Vertex moves applied at less than full length.
    pub moves_shortened: usize,
    /// Boundary vertices held fixed (shape corners, turning points, off-shape vertices).
    pub fixed_vertices: usize,
    /// Lattice remeshing: interior vertices merged into a node another vertex took.
    pub vertices_merged: usize,
    /// Lattice remeshing: interior vertices dropped (node within half a pitch of the boundary).
    pub vertices_dropped: usize,
    /// Lattice remeshing: vacant lattice nodes filled with a new vertex.
    pub vertices_added: usize,
    /// Singularities of the field aligned to, on the input mesh (face ids of the input mesh).
    pub singularities: Vec<Singularity>,
}

/// Output of [`align`].
#[derive(Debug, Clone)]
pub struct Alignment {
    /// The aligned triangle mesh (validated). Without `remesh`: same vertex count and indices, same
    /// boundary loops. With it: the boundary vertices come first, in their input order, with
    /// the same loops; the interior vertices are new (lattice nodes).
    pub mesh: PolyMesh,
    /// Measurements.
    pub report: AlignReport,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Interior,
    Fixed,
    /// Slides between its boundary neighbours.
    Slide(u32, u32),
}

/// The triangle mesh being aligned, with what every vertex carries: its cross (sampled once,
/// where the vertex starts) and its target spacing.
struct Work {
    pos: Vec<DVec2>,
    tris: Vec<[u32; 3]>,
    /// adj[t][k]: triangle across edge (tris[t][k], tris[t][k+1]), NONE on the boundary.
    adj: Vec<[u32; 3]>,
    /// Per vertex: the cross as z = e^{4iθ}.
    z: Vec<DVec2>,
    /// Per vertex: the cross's first arm (cos θ, sin θ).
    d1: Vec<DVec2>,
    /// Per vertex: the target spacing s, mm.
    h: Vec<f64>,
}

/// Quality 4√3·A / Σℓ², 0 for inverted triangles.
fn quality(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let area2 = (b - a).perp_dot(c - a);
    let s = (b - a).length_squared() + (c - b).length_squared() + (a - c).length_squared();
    if !(area2 > 0.0) || !(s > 0.0) {
        0.0
    } else {
        2.0 * 3f64.sqrt() * area2 / s
    }
}

/// cos 4δ of the edge p → q against the cross blended from its ends' z (e^{4iθ}, averaged and
/// normalised: the field at the midpoint, linear in z). δ = acos(·)/4 is
/// [`angle_deviation_rad`](crate::field::angle_deviation_rad); larger is better aligned. 1 for a zero-length edge.
#[inline]
fn cos4_dev(p: DVec2, q: DVec2, za: DVec2, zb: DVec2) -> f64 {
    let d = q - p;
    let r2 = d.length_squared();
    if !(r2 > 0.0) {
        return 1.0;
    }
    let e2 = DVec2::new(d.x * d.x - d.y * d.y, 2.0 * d.x * d.y) / r2;
    let e4 = DVec2::new(e2.x * e2.x - e2.y * e2.y, 2.0 * e2.x * e2.y);
    let z = za + zb;
    let l = z.length();
    let z = if l > 1e-9 { z / l } else { za };
    e4.dot(z).clamp(-1.0, 1.0)
}

/// δ in radians from [`cos4_dev`].
#[inline]
fn dev_of_cos4(c: f64) -> f64 {
    0.25 * c.acos()
}

/// x rounded to the nearest integer (ties to even) for |x| < 2⁵¹, without a libm call.
#[inline]
pub(crate) fn round_fast(x: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    (x + MAGIC) - MAGIC
}

/// Counting-sort CSR of (key, value) pairs with keys < n.
fn csr(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; n + 1];
    for (k, _) in pairs.clone() {
        start[k as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; start[n] as usize];
    for (k, v) in pairs {
        items[fill[k as usize] as usize] = v;
        fill[k as usize] += 1;
    }
    (start, items)
}

impl Work {
    fn from_mesh(mesh: &PolyMesh) -> Result<Work> {
        let nf = mesh.num_faces();
        // Per face in parallel (kept in face order); the first non-triangle is the error.
        let rows: Vec<Option<([u32; 3], [u32; 3])>> = (0..nf as u32)
            .into_par_iter()
            .with_min_len(4096)
            .map(|f| {
                let h0 = mesh.face_half_edge(f);
                let hs = [h0, mesh.next(h0), mesh.next(mesh.next(h0))];
                (mesh.next(hs[2]) == h0).then(|| (hs.map(|h| mesh.origin(h)), hs.map(|h| mesh.face(h ^ 1).unwrap_or(NONE))))
            })
            .collect();
        if let Some(f) = rows.iter().position(Option::is_none) {
            return Err(Error::invalid(
                "mesh",
                format!("face {f} has {} vertices; align needs a triangle mesh", mesh.face_degree(f as u32)),
            ));
        }
        // Every row is `Some` now; unwrapping keeps the iterator indexed, so `unzip` writes
        // straight into two presized vectors (`flatten` would collect through linked chunks).
        let (tris, adj) = rows.into_par_iter().with_min_len(4096).map(Option::unwrap).unzip();
        Ok(Work { pos: mesh.positions().to_vec(), tris, adj, z: Vec::new(), d1: Vec::new(), h: Vec::new() })
    }

    /// Sets every vertex's cross from its angle (radians).
    fn set_field(&mut self, angles: &[f64]) {
        (self.z, self.d1) = angles
            .par_iter()
            .map(|&t| {
                let (s, c) = t.sin_cos();
                // e^{4iθ} = (e^{iθ})⁴.
                let (c2, s2) = (c * c - s * s, 2.0 * c * s);
                (DVec2::new(c2 * c2 - s2 * s2, 2.0 * c2 * s2), DVec2::new(c, s))
            })
            .unzip();
    }

    #[inline]
    fn cos4(&self, a: u32, b: u32) -> f64 {
        cos4_dev(self.pos[a as usize], self.pos[b as usize], self.z[a as usize], self.z[b as usize])
    }

    /// Neighbour lists: every half-edge a → b of a triangle lists b at a; a boundary edge also
    /// lists a at b (its reverse is in no triangle).
    fn neighbours(&self) -> (Vec<u32>, Vec<u32>) {
        let pairs = self.tris.iter().zip(&self.adj).flat_map(|(tri, adj)| {
            (0..3).flat_map(move |k| {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let back = (adj[k] == NONE).then_some((b, a));
                std::iter::once((a, b)).chain(back)
            })
        });
        csr(self.pos.len(), pairs)
    }

    fn incident(&self) -> (Vec<u32>, Vec<u32>) {
        csr(self.pos.len(), self.tris.iter().enumerate().flat_map(|(t, tri)| tri.map(|v| (v, t as u32))))
    }

    /// The mesh (the triangles stay CCW and manifold through moves and flips by construction;
    /// debug builds validate it).
    fn to_mesh(&self) -> Result<PolyMesh> {
        Ok(PolyMesh::from_triangles_unchecked(self.pos.clone(), &self.tris, &self.adj))
    }

    fn stats(&self, bins: usize) -> Result<EdgeStats> {
        // Undirected edges in `edges()` order: side k of triangle t owns its edge when it is a
        // boundary side or the twin is in a later triangle. Per side: cos 4δ, δ°, length and
        // |ℓ/s − 1| (s the mean of the ends' spacings); both sides of an interior edge give the
        // same bits (every term is symmetric in the ends). Sums are taken per chunk of
        // triangles in order and the chunks' partial sums added in chunk order (fixed chunks:
        // the same result for any thread count).
        const CHUNK: usize = 4096;
        #[derive(Default)]
        struct Part {
            hist: Vec<u64>,
            edges: usize,
            dsum: f64,
            below10: usize,
            wsum: f64,
            lsum: f64,
            serr: f64,
            sarm: f64,
            narm: usize,
            two_best: f64,
            bad: Option<f64>,
        }
        let parts: Vec<Part> = (0..self.tris.len().div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut p = Part { hist: vec![0; bins], ..Part::default() };
                for t in c * CHUNK..((c + 1) * CHUNK).min(self.tris.len()) {
                    let tri = self.tris[t];
                    let cs = [0, 1, 2].map(|k| self.cos4(tri[k], tri[(k + 1) % 3]));
                    let ds = cs.map(|c| dev_of_cos4(c).to_degrees());
                    for k in 0..3 {
                        let u = self.adj[t][k];
                        if !(u == NONE || (u as usize) > t) {
                            continue;
                        }
                        let (a, b) = (tri[k], tri[(k + 1) % 3]);
                        let d = ds[k];
                        let len = (self.pos[b as usize] - self.pos[a as usize]).length();
                        let s = 0.5 * (self.h[a as usize] + self.h[b as usize]);
                        let err = (len / s - 1.0).abs();
                        if !(-1e-9..=45.0 + 1e-9).contains(&d) {
                            p.bad.get_or_insert(d);
                        }
                        let bin = ((d.clamp(0.0, 45.0) / 45.0) * bins as f64) as usize;
                        p.hist[bin.min(bins - 1)] += 1;
                        p.edges += 1;
                        p.dsum += d;
                        p.below10 += (d < 10.0) as usize;
                        p.wsum += len * d;
                        p.lsum += len;
                        p.serr += err;
                        if d <= 22.5 {
                            p.sarm += err;
                            p.narm += 1;
                        }
                    }
                    // The two best-aligned sides: the two largest cos 4δ.
                    let mut o = [0, 1, 2];
                    o.sort_by(|&x, &y| cs[y].total_cmp(&cs[x]));
                    p.two_best += 0.5 * (ds[o[0]] + ds[o[1]]);
                }
                p
            })
            .collect();
        let mut all = Part { hist: vec![0; bins], ..Part::default() };
        for p in &parts {
            if let Some(d) = p.bad {
                return Err(Error::out_of_range("edge deviation (degrees)", d, 0.0, 45.0));
            }
            for (h, x) in all.hist.iter_mut().zip(&p.hist) {
                *h += x;
            }
            all.edges += p.edges;
            all.dsum += p.dsum;
            all.below10 += p.below10;
            all.wsum += p.wsum;
            all.lsum += p.lsum;
            all.serr += p.serr;
            all.sarm += p.sarm;
            all.narm += p.narm;
            all.two_best += p.two_best;
        }
        let n = all.edges.max(1) as f64;
        Ok(EdgeStats {
            edges: all.edges,
            histogram_deg: all.hist,
            mean_deviation_deg: all.dsum / n,
            length_weighted_mean_deviation_deg: if all.lsum > 0.0 { all.wsum / all.lsum } else { 0.0 },
            mean_two_best_deviation_deg: all.two_best / self.tris.len().max(1) as f64,
            fraction_below_10_deg: all.below10 as f64 / n,
            spacing_error: all.serr / n,
            spacing_error_arms: if all.narm > 0 { all.sarm / all.narm as f64 } else { 0.0 },
        })
    }

    /// One flip pass over the triangles with `visit[t]` (all when `None`), in index order;
    /// returns the number of flips.
    fn flip_pass(&mut self, visit: Option<&[bool]>, max_len_factor: f64, min_gain_rad: f64, min_quality: f64) -> usize {
        let mut flips = 0;
        let limit = 8 * self.tris.len() + 16;
        let c_skip = (4.0 * min_gain_rad).cos();
        for t in 0..self.tris.len() {
            if visit.is_some_and(|v| !v[t]) {
                continue;
            }
            let mut k = 0;
            while k < 3 {
                let u = self.adj[t][k];
                // Each interior edge once per pass: from its lower triangle, unless only the
                // higher one is visited.
                if u == NONE || ((u as usize) < t && visit.is_none_or(|v| v[u as usize])) {
                    k += 1;
                    continue;
                }
                let u = u as usize;
                let tri = self.tris[t];
                let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
                let Some(j) = (0..3).find(|&j| self.tris[u][j] == b) else {
                    k += 1;
                    continue;
                };
                let c_old = self.cos4(a, b);
                // δ_old ≤ gain: nothing can beat it by the gain (c = cos 4δ).
                if c_old >= c_skip {
                    k += 1;
                    continue;
                }
                let d = self.tris[u][(j + 2) % 3];
                let c_new = self.cos4(c, d);
                if !(c_new > c_old) {
                    k += 1;
                    continue;
                }
                let [pa, pb, pc, pd] = [a, b, c, d].map(|v| self.pos[v as usize]);
                if !(dev_of_cos4(c_old) - dev_of_cos4(c_new) > min_gain_rad) || !(orient(pc, pa, pd) > 0.0) || !(orient(pd, pb, pc) > 0.0) {
                    k += 1;
                    continue;
                }
                // Spacing: the new edge may not be longer than the old one unless it stays within
                // the diagonal of a target-size square (√2·s).
                let s_mid = self.h[c as usize].min(self.h[d as usize]);
                if (pd - pc).length() > (pb - pa).length().max(max_len_factor * s_mid) {
                    k += 1;
                    continue;
                }
                let q_old = quality(pa, pb, pc).min(quality(pb, pa, pd));
                let q_new = quality(pc, pa, pd).min(quality(pd, pb, pc));
                if q_new < min_quality && q_new < q_old {
                    k += 1;
                    continue;
                }
                // Outer neighbours: t: b→c = adj[t][k+1], c→a = adj[t][k+2]; u: a→d = adj[u][j+1], d→b = adj[u][j+2].
                let n_bc = self.adj[t][(k + 1) % 3];
                let n_ca = self.adj[t][(k + 2) % 3];
                let n_ad = self.adj[u][(j + 1) % 3];
                let n_db = self.adj[u][(j + 2) % 3];
                // New t = [c, a, d]: c→a n_ca, a→d n_ad, d→c u. New u = [d, b, c]: d→b n_db, b→c n_bc, c→d t.
                self.tris[t] = [c, a, d];
                self.adj[t] = [n_ca, n_ad, u as u32];
                self.tris[u] = [d, b, c];
                self.adj[u] = [n_db, n_bc, t as u32];
                self.repoint(n_ad, u as u32, t as u32);
                self.repoint(n_bc, t as u32, u as u32);
                flips += 1;
                // The triangle changed: look at its edges again from the start. Every flip lowers
                // Σδ over all edges strictly, so this terminates; the cap is a safety net only.
                k = 0;
                if flips >= limit {
                    return flips;
                }
            }
        }
        flips
    }

    fn repoint(&mut self, n: u32, from: u32, to: u32) {
        if n == NONE {
            return;
        }
        for s in self.adj[n as usize].iter_mut() {
            if *s == from {
                *s = to;
                return;
            }
        }
    }
}

/// Validates `mesh` against `shape` and classifies its vertices.
fn classify(mesh: &PolyMesh, shape: &TargetShape) -> Vec<Kind> {
    let n = mesh.num_vertices();
    let mut kind = vec![Kind::Interior; n];
    let scale = shape.bbox().size().max_element();
    let on_tol = 1e-9f64.max(1e-12 * scale);
    for lp in mesh.boundary_loops() {
        let m = lp.len();
        for i in 0..m {
            let (a, v, b) = (lp[(i + m - 1) % m], lp[i], lp[(i + 1) % m]);
            let (pa, pv, pb) = (mesh.position(a), mesh.position(v), mesh.position(b));
            let (u, w) = (pv - pa, pb - pv);
            let straight = u.perp_dot(w).abs() <= 1e-9 * u.length() * w.length() && u.dot(w) > 0.0;
            let bp = shape.closest_boundary_point(pv);
            let (s, e) = shape.edge(bp.edge);
            let at_corner = (pv - s).length() <= on_tol || (pv - e).length() <= on_tol;
            kind[v as usize] = if straight && !at_corner && bp.distance <= on_tol { Kind::Slide(a, b) } else { Kind::Fixed };
        }
    }
    kind
}

/// Neighbour lists of the current mesh.
struct Frame {
    nb_start: Vec<u32>,
    nb: Vec<u32>,
}

/// (score, x, y, neighbour) of the neighbour closest to one frame direction.
type Best = (f64, f64, f64, u32);

/// The relocation proposal for `v` (new position), reading only `pos`.
fn propose(v: usize, pos: &[DVec2], w: &Work, fr: &Frame, o: &AlignOptions, alpha: f64, beta: f64) -> DVec2 {
    let p = pos[v];
    let d1 = w.d1[v];
    let d2 = d1.perp();
    if o.rule == RelocationRule::Lattice {
        return propose_lattice(v, pos, w, fr, d1, d2, o);
    }
    // best[k] = (score, x, y, neighbour) for +d1, +d2, −d1, −d2.
    let mut best = [(f64::NEG_INFINITY, 0.0, 0.0, 0u32); 4];
    for &q in &fr.nb[fr.nb_start[v] as usize..fr.nb_start[v + 1] as usize] {
        let r = pos[q as usize] - p;
        let len = r.length();
        if !(len > 0.0) {
            continue;
        }
        let (x, y) = (r.dot(d1), r.dot(d2));
        for (k, s) in [x, y, -x, -y].into_iter().enumerate() {
            if s / len > best[k].0 {
                best[k] = (s / len, x, y, q);
            }
        }
    }
    let s_of = |q: u32| 0.5 * (w.h[v] + w.h[q as usize]);
    // Along one axis: `a` = coordinate being updated, `b` = the other; pos/neg = neighbours along
    // the other axis (for collinearity and snap), fwd/back = along this axis (for spacing).
    let axis = |coord: &dyn Fn(&Best) -> f64, other: &dyn Fn(&Best) -> f64, pos_o: usize, neg_o: usize, fwd: usize, back: usize| -> f64 {
        let (qp, qn) = (&best[pos_o], &best[neg_o]);
        let (mut colin, mut snap) = (0.0, 0.0);
        if qp.0 > 0.0 && qn.0 > 0.0 && other(qp) > 0.0 && other(qn) < 0.0 {
            let (yp, yn) = (other(qp).abs(), other(qn).abs());
            colin = (yn * coord(qp) + yp * coord(qn)) / (yp + yn);
            snap = if coord(qp).abs() <= coord(qn).abs() { coord(qp) } else { coord(qn) };
        } else if qp.0 > 0.0 && other(qp) > 0.0 {
            snap = coord(qp);
            colin = snap;
        } else if qn.0 > 0.0 && other(qn) < 0.0 {
            snap = coord(qn);
            colin = snap;
        }
        let (qf, qb) = (&best[fwd], &best[back]);
        let mut spacing = 0.0;
        if qf.0 > 0.0 && qb.0 > 0.0 && coord(qf) > 0.0 && coord(qb) < 0.0 {
            let (xf, xb) = (coord(qf), coord(qb));
            spacing = match o.rule {
                RelocationRule::Lkh | RelocationRule::Lattice => 0.5 * (xf + xb),
                RelocationRule::SpacingWeighted => {
                    let (sf, sb) = (s_of(qf.3), s_of(qb.3));
                    if sf == sb {
                        0.5 * (xf + xb)
                    } else {
                        xb + (xf - xb) * sb / (sf + sb)
                    }
                }
            };
        }
        o.lambda * (alpha * colin + (1.0 - alpha - beta) * snap + beta * spacing)
    };
    let dx = axis(&|b| b.1, &|b| b.2, 1, 3, 0, 2);
    let dy = axis(&|b| b.2, &|b| b.1, 0, 2, 1, 3);
    let out = p + dx * d1 + dy * d2;
    if out.is_finite() {
        out
    } else {
        p
    }
}

/// The [`RelocationRule::Lattice`] proposal (see the module docs).
fn propose_lattice(v: usize, pos: &[DVec2], w: &Work, fr: &Frame, d1: DVec2, d2: DVec2, o: &AlignOptions) -> DVec2 {
    let p = pos[v];
    let (mut sum, mut wsum) = (DVec2::ZERO, 0.0);
    for &q in &fr.nb[fr.nb_start[v] as usize..fr.nb_start[v + 1] as usize] {
        let r = pos[q as usize] - p;
        let h = 0.5 * (w.h[v] + w.h[q as usize]);
        let inv = 1.0 / h;
        let (x, y) = (r.dot(d1) * inv, r.dot(d2) * inv);
        let (mut a, mut b) = (round_fast(x).clamp(-1.0, 1.0), round_fast(y).clamp(-1.0, 1.0));
        if a == 0.0 && b == 0.0 {
            if x.abs() >= y.abs() {
                a = x.signum();
            } else {
                b = y.signum();
            }
        }
        let wt = if a != 0.0 && b != 0.0 { LATTICE_DIAGONAL_WEIGHT } else { 1.0 };
        sum += wt * (pos[q as usize] - h * (a * d1 + b * d2));
        wsum += wt;
    }
    if !(wsum > 0.0) {
        return p;
    }
    let out = p + o.lambda * (sum / wsum - p);
    if out.is_finite() {
        out
    } else {
        p
    }
}

/// Weight of a diagonal neighbour in [`propose_lattice`] (an axis neighbour weighs 1).
const LATTICE_DIAGONAL_WEIGHT: f64 = 0.5;

/// Moves shorter than this many target spacings are not applied (a vertex already in place).
const MIN_MOVE: f64 = 1e-6;

/// Moves every vertex towards its proposal at once (Jacobi). A triangle that would invert, or
/// fall below `min_quality` and below its own quality before, sends each of its moving vertices
/// back to ½, ¼, ⅛ of its step, then to where it was, until no triangle is bad; a triangle whose
/// vertices are all back is the old one, so this ends. Sliding vertices stay on the shape's
/// ring between their two boundary neighbours. Deterministic (every decision is collected in
/// index order). Returns the vertices that moved, and how many moved less than asked or not.
#[allow(clippy::too_many_arguments)]
fn apply_moves(
    w: &mut Work,
    kind: &[Kind],
    shape: &TargetShape,
    proposals: &[DVec2],
    inc_start: &[u32],
    inc: &[u32],
    min_quality: f64,
) -> (Vec<u32>, usize, usize) {
    let n = w.pos.len();
    let old = &w.pos;
    let cand = |v: usize, target: DVec2, f: f64| -> DVec2 {
        let c = old[v] + f * (target - old[v]);
        if matches!(kind[v], Kind::Slide(..)) {
            shape.closest_boundary_point(c).point
        } else {
            c
        }
    };
    let target: Vec<DVec2> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| match kind[v] {
            Kind::Fixed => old[v],
            Kind::Interior => proposals[v],
            Kind::Slide(a, b) => {
                let (pa, pb) = (old[a as usize], old[b as usize]);
                let ab = pb - pa;
                let t = ((proposals[v] - pa).dot(ab) / ab.length_squared()).clamp(0.1, 0.9);
                pa + t * ab
            }
        })
        .collect();
    let movers: Vec<u32> =
        (0..n as u32).filter(|&v| (target[v as usize] - old[v as usize]).length() > MIN_MOVE * w.h[v as usize]).collect();
    if movers.is_empty() {
        return (movers, 0, 0);
    }
    // The triangles to check: those at a moving vertex (all of them when most vertices move).
    let tri_list: Vec<u32> = if 2 * movers.len() > n {
        (0..w.tris.len() as u32).collect()
    } else {
        let mut mark = vec![false; w.tris.len()];
        let mut list = Vec::new();
        for &v in &movers {
            for &t in &inc[inc_start[v as usize] as usize..inc_start[v as usize + 1] as usize] {
                if !mark[t as usize] {
                    mark[t as usize] = true;
                    list.push(t);
                }
            }
        }
        list
    };
    let q_old: Vec<f64> = tri_list
        .par_iter()
        .with_min_len(1024)
        .map(|&t| {
            let [a, b, c] = w.tris[t as usize].map(|x| old[x as usize]);
            quality(a, b, c)
        })
        .collect();
    let first: Vec<DVec2> = movers.par_iter().with_min_len(1024).map(|&v| cand(v as usize, target[v as usize], 1.0)).collect();
    let old = w.pos.clone();
    for (&v, &p) in movers.iter().zip(&first) {
        w.pos[v as usize] = p;
    }
    // Step index per vertex: 0 full, 1..=3 halved that often, 4 back where it was.
    let mut step = vec![0u8; n];
    let mut round_of = vec![0u32; n];
    let mut round = 0u32;
    loop {
        let pos = &w.pos;
        let bad: Vec<u32> = tri_list
            .par_iter()
            .zip(&q_old)
            .with_min_len(1024)
            .filter(|(&t, &q0)| {
                let [a, b, c] = w.tris[t as usize].map(|x| pos[x as usize]);
                if !(orient(a, b, c) > 0.0) {
                    return true;
                }
                let q = quality(a, b, c);
                q < min_quality && q < q0
            })
            .map(|(&t, _)| t)
            .collect();
        if bad.is_empty() {
            break;
        }
        round += 1;
        let mut changed = false;
        for &t in &bad {
            for x in w.tris[t as usize] {
                let v = x as usize;
                if step[v] >= 4 || round_of[v] == round || old[v] == w.pos[v] && step[v] == 0 {
                    continue;
                }
                round_of[v] = round;
                step[v] += 1;
                w.pos[v] = if step[v] >= 4 {
                    old[v]
                } else {
                    let c = old[v] + 0.5f64.powi(step[v] as i32) * (target[v] - old[v]);
                    if matches!(kind[v], Kind::Slide(..)) {
                        shape.closest_boundary_point(c).point
                    } else {
                        c
                    }
                };
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let shortened = movers.iter().filter(|&&v| (1..4).contains(&step[v as usize])).count();
    let rejected = movers.iter().filter(|&&v| step[v as usize] >= 4).count();
    let moved = movers.into_iter().filter(|&v| step[v as usize] < 4).collect();
    (moved, shortened, rejected)
}

/// Aligns the edges of triangle mesh `mesh` with `field` (see the module docs).
///
/// Inputs: `mesh` a triangle mesh (e.g. [`crate::triangulation::triangulate`]'s) whose boundary
/// vertices lie on `shape`'s rings; `shape` the target shape (mm); `field` the cross field
/// intent; `target_spacing(p)` the desired length of field-aligned edges (quad sides) at `p`, mm,
/// finite and > 0 (called on this thread only, once per vertex — every vertex carries its
/// spacing and its cross from where it starts; lattice nodes sample the spacing where they are
/// placed and take the cross of the vertex they come from); `options` (validated); `progress`
/// reported once per iteration, `false` → `Err(Cancelled)`.
/// Output: the moved and flipped mesh (same vertex indices, boundary loops and shape; with
/// `remesh` the interior vertices are new, see [`Alignment::mesh`]) and an
/// [`AlignReport`]. Errors: bad options (naming the field), a non-triangle face, a bad spacing,
/// a field problem while smoothing.
pub fn align(
    mesh: &PolyMesh,
    shape: &TargetShape,
    field: &dyn DirectionField,
    target_spacing: &dyn Fn(DVec2) -> f64,
    options: &AlignOptions,
    progress: &mut Progress,
) -> Result<Alignment> {
    options.validate()?;
    let mut w = Work::from_mesh(mesh)?;
    if w.tris.is_empty() {
        return Err(Error::invalid("mesh", "has no faces"));
    }
    let bad_spacing = |s: f64| !(s > 0.0) || !s.is_finite();
    let spacing_error =
        |s: f64, p: DVec2| Error::invalid("target_spacing", format!("must be finite and > 0, got {s} at ({}, {})", p.x, p.y));
    let check_spacing = |p: DVec2| -> Result<f64> {
        let s = target_spacing(p);
        if bad_spacing(s) {
            return Err(spacing_error(s, p));
        }
        Ok(s)
    };
    progress.report(0.0)?;
    // The field aligned to, at the vertices.
    let faces = PolyMeshFaces::new(mesh);
    let (angles, sings): (Vec<f64>, Vec<Singularity>) = match &options.field {
        FieldSmoothing::AsIs => {
            let angles: Vec<f64> = w.pos.par_iter().map(|&p| field.angle_rad(p)).collect();
            if let Some(i) = angles.iter().position(|a| !a.is_finite()) {
                return Err(Error::NonFinite { argument: format!("field angle at vertex {i}"), value: angles[i] });
            }
            let sings = singularities(faces.view(), &angles)?;
            (angles, sings)
        }
        FieldSmoothing::Smooth(co) => {
            let cf = smooth_cross_field(faces.view(), field, co, &mut progress.sub(0.0, 0.1))?;
            (cf.angles_rad, cf.singularities)
        }
    };
    drop(faces);
    let mut kind = classify(mesh, shape);
    let fixed_vertices = kind.iter().filter(|k| matches!(k, Kind::Fixed)).count();
    // Collected at its exact size first (collecting `Result`s grows the vector step by step).
    w.h = w.pos.iter().map(|&p| target_spacing(p)).collect();
    if let Some(i) = w.h.iter().position(|&s| bad_spacing(s)) {
        return Err(spacing_error(w.h[i], w.pos[i]));
    }
    w.set_field(&angles);
    let bins = options.histogram_bins;
    // With the remeshing, the input's statistics are taken during its bulk load, which is
    // single-threaded.
    let mut before = None;
    let remeshed = if options.remesh {
        let ((nb_start, nb), (frames, loops)) = rayon::join(
            || w.neighbours(),
            || (w.d1.par_iter().map(|&d| (d, d.perp())).collect::<Vec<(DVec2, DVec2)>>(), mesh.boundary_loops()),
        );
        let g = lattice::Graph { start: &nb_start, items: &nb };
        let (wr, before) = (&w, &mut before);
        Some(lattice::remesh(
            &w.pos,
            &g,
            &kind,
            &loops,
            shape,
            &frames,
            &w.h,
            &angles,
            &check_spacing,
            options.position_sweeps,
            move || *before = Some(wr.stats(bins)),
        )?)
    } else {
        None
    };
    let before = match before {
        Some(b) => b?,
        None => w.stats(bins)?,
    };
    let (mut merged, mut dropped, mut added) = (0, 0, 0);
    if let Some(r) = remeshed {
        (merged, dropped, added) = (r.merged, r.dropped, r.added);
        kind = r.kind;
        w = Work { pos: r.pos, tris: r.tris, adj: r.adj, z: Vec::new(), d1: Vec::new(), h: r.h };
        w.set_field(&r.angles);
    }
    let n = w.pos.len();
    let (mut flips, mut rejected, mut shortened) = (0usize, 0usize, 0usize);
    let iters = options.iterations;
    let mut fr = Frame { nb_start: Vec::new(), nb: Vec::new() };
    let (mut inc_start, mut inc) = (Vec::new(), Vec::new());
    let mut visit: Vec<bool> = Vec::new();
    let mut connectivity_changed = true;
    for it in 0..iters {
        let (alpha, beta) = options.schedule(it, iters);
        if connectivity_changed {
            ((fr.nb_start, fr.nb), (inc_start, inc)) = rayon::join(|| w.neighbours(), || w.incident());
        }
        let proposals: Vec<DVec2> = (0..n)
            .into_par_iter()
            .with_min_len(1024)
            .map(|v| if kind[v] == Kind::Fixed { w.pos[v] } else { propose(v, &w.pos, &w, &fr, options, alpha, beta) })
            .collect();
        visit.clear();
        visit.resize(w.tris.len(), it == 0);
        let (moved, short, rej) = apply_moves(&mut w, &kind, shape, &proposals, &inc_start, &inc, options.min_quality);
        shortened += short;
        rejected += rej;
        for &v in moved.iter() {
            for &t in &inc[inc_start[v as usize] as usize..inc_start[v as usize + 1] as usize] {
                visit[t as usize] = true;
            }
        }
        connectivity_changed = false;
        // After a lattice remesh the connectivity is already Delaunay on lattice nodes: one flip
        // pass at the end (measured on the paper's samples: the same δ as a pass every round).
        if options.flips && (!options.remesh || it + 1 == iters) {
            let f = w.flip_pass(Some(&visit), options.flip_max_length, options.flip_min_gain_deg.to_radians(), options.min_quality);
            flips += f;
            connectivity_changed = f > 0;
        }
        progress.report(0.1 + 0.85 * (it + 1) as f64 / iters as f64)?;
    }
    let (after, out) = rayon::join(|| w.stats(bins), || w.to_mesh());
    let (after, out) = (after?, out?);
    progress.report(1.0)?;
    Ok(Alignment {
        mesh: out,
        report: AlignReport {
            before,
            after,
            flips,
            iterations: iters,
            moves_rejected: rejected,
            moves_shortened: shortened,
            fixed_vertices,
            vertices_merged: merged,
            vertices_dropped: dropped,
            vertices_added: added,
            singularities: sings,
        },
    })
}
