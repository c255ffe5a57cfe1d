//! Stage 5 — quadrangulation (docs/pipeline.md §5): pair the triangles of a triangle mesh into
//! strictly convex quads by removing one diagonal per pair.
//!
//! [`quadrangulate`] takes a [`PolyMesh`] (triangles; other faces are kept as they are) and a
//! [`DirectionField`], and returns a quad-dominant [`QuadMesh`] plus a [`QuadReport`].
//!
//! # Candidates
//! An interior edge is a *candidate* when both its faces are triangles and the quad left by
//! removing it is **strictly convex**: all four corners turn left by the exact `orient2d` sign
//! (Shewchuk's adaptive predicate), so no rounding can let a flat or reflex corner through. Its
//! quality η = 1 − max_k |90° − α_k| / 90° (gmsh's quad quality, α_k the corner angles) is then
//! in (0, 1]; a candidate must also have η ≥ [`QuadOptions::min_quality`]. Its deviation
//! δ ∈ [0°, 45°] is [`angle_deviation_rad`] of the edge from the field at the edge midpoint
//! (45° = diagonal to the cross, i.e. the edge *should* go). Boundary edges are never candidates.
//!
//! # Methods ([`QuadMethod`])
//! - `Greedy` — the paper's: candidates by δ descending (ties: lower edge index first); a
//!   candidate is taken when both triangles are still unpaired. `O(E log E)`.
//! - `Matching` (default) — a matching on the triangle adjacency graph (vertices = triangles,
//!   edges = candidates) with weight w = η + `delta_weight` · δ/45°:
//!   1. greedy by w descending (ties: lower edge index) — a ½-approximation of the maximum
//!      weight;
//!   2. with `max_cardinality` (default on) and `exchange_pairs` > 0: from every unpaired
//!      triangle, the augmenting path that gives up the least weight (best-first search over
//!      alternating paths, at most 256 expansions, simple paths only), applied at once. Every
//!      augmentation flips all pairs on its path; the blossom search below takes the first
//!      (shortest) path it meets, and on a well-aligned mesh that path can run across many good
//!      pairs. Measured on the uniform square (field 30°, no quality floor): δ 9.0° → 8.4°.
//!      Then Edmonds' augmenting-path search with blossom
//!      shrinking from every unpaired triangle. When it ends **no augmenting path exists, so
//!      the number of quads is the maximum possible over all matchings of candidate pairs**
//!      (Berge's theorem). An augmentation flips the path's pairs, so weight is not optimised
//!      on those paths.
//!   3. without `max_cardinality`: every augmenting path of length 3 (free triangle – paired
//!      triangle ═ paired triangle – free triangle) that increases the total weight is
//!      applied until none is left; the weight only rises, so the ½ guarantee of step 1 holds.
//!   4. with `exchange_pairs` > 0 (default 4): weight-raising exchanges that keep the number
//!      of quads — alternating cycles and leftover-moving alternating paths of at most that many
//!      pairs — in up to two passes, starting at triangles within `exchange_pairs` steps of an
//!      unpaired triangle or of one whose pair the augmentations changed (the reach of one
//!      search: elsewhere the greedy pairs stand). The search branches twice per pair, so its
//!      cost grows about 2^pairs per start. Measured on the 10⁵-point benchmark mesh (lattice
//!      aligned, no quality floor): mean output edge δ 3.599° with no exchanges, 3.420° at 4
//!      pairs, 3.408° at 10; matching 0.27 / 0.62 / 2.1 s. The default was 10 before.
//!
//!   **Guarantee:** exact maximum cardinality (with `max_cardinality`), and at least half the
//!   maximum weight without it. This is *not* an exact maximum-weight matching (gmsh's
//!   Blossom-Quad): the crates available (`mwmatching` 0.1.1, a 2018 port of van Rantwijk's
//!   `O(V³)` solver with `i32` weights; `integer-blossom`, which takes a dense `n × n` weight
//!   table) do not scale to 10⁵ triangles, so we do not depend on them.
//!
//!   Cost: one search is a breadth-first alternating search that stops at the first augmenting
//!   path; it touches only the region it explores (arrays are reset through a touched list).
//!   A search that fails leaves a Hungarian tree, whose vertices can never lie on a later
//!   augmenting path (Edmonds 1965): they leave the graph, so every triangle is in at most one
//!   failed search and the failed searches together cost `O(E)`. Successful searches are
//!   `O(E)` each in the worst case; in practice the unpaired triangles are few and close to a
//!   partner.
//!
//! **Default: `Matching` with `max_cardinality`.** Greedy pairing depends on the points being
//! aligned with the field beforehand (docs/pipeline.md §5 measured 86.8% for unaligned Poisson-disk
//! points against 98.2% with a matching); the matching gives the most quads the candidates allow
//! at a small extra cost.
//!
//! # Parity and all-quad meshes
//! A pairing leaves at least T mod 2 triangles. An all-quad result needs an even triangle count:
//! in a triangulation T = 2V − V_b − 2 + 2H, so T ≡ V_b (mod 2), and
//! [`TriangulationOptions::even_boundary`](crate::triangulation::TriangulationOptions::even_boundary)
//! makes V_b even. Even parity is necessary, not sufficient: triangles can still be left over
//! (no perfect matching among the *convex* pairs, e.g. a triangle whose three neighbours form
//! reflex quads). [`QuadReport::leftover_triangles`] is what remained; nothing splits or moves
//! vertices to remove it — a caller who needs all-quad output must check it is 0.
//!
//! # Quality
//! Any strictly convex pair is a candidate, so on unaligned points the matching's augmenting
//! paths can use near-flat quads (measured η_min ≈ 0.000 on LBG points, η mean 0.59). Raise
//! [`QuadOptions::min_quality`] (e.g. 0.2) to trade quad count for quality.
//!
//! # Limits
//! Input faces: any (validated mesh); only triangle pairs are merged. The field must return a
//! finite angle at every interior edge midpoint (else `NonFinite`).

use crate::error::{check_finite, check_range, Error, Result};
use crate::field::{angle_deviation_rad, DirectionField};
use crate::mesh::PolyMesh;
use crate::progress::Progress;
use crate::shape::orient;
use glam::DVec2;
use rayon::prelude::*;

const NO: u32 = u32::MAX;

/// How triangles are paired. See the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum QuadMethod {
    /// The paper's: edges by deviation δ descending, remove when both triangles are unpaired.
    Greedy,
    /// Weighted matching (greedy by weight + augmenting paths).
    #[default]
    Matching,
}

/// Options of [`quadrangulate`]. `Default` plus `with_*` builders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadOptions {
    /// Pairing method (default [`QuadMethod::Matching`]).
    pub method: QuadMethod,
    /// Weight of the diagonal's deviation in the matching weight w = η + delta_weight · δ/45°;
    /// in [0, 100], default 2 (with the exchanges, measured on a uniform square: 2 lowers the
    /// pattern's δ more than 0.5, 5 or 20). Ignored by `Greedy`.
    pub delta_weight: f64,
    /// Matching only: make the number of quads maximum (default true).
    pub max_cardinality: bool,
    /// Smallest quad quality η accepted for a pair, in [0, 1); default 0 (any strictly convex quad).
    pub min_quality: f64,
    /// Matching only: after pairing, apply weight-raising exchanges that keep the number of
    /// quads — alternating cycles through a pair, and alternating paths that move a leftover
    /// triangle — of at most this many pairs, in up to two passes (default 4; 0 = off, at most
    /// 16). Augmentations flip whole paths regardless of weight; this wins some of it back.
    /// The search branches twice per pair, so its cost grows about 2^pairs per start (see the
    /// module docs for measurements). With `max_cardinality`, > 0 also enables the least-loss
    /// augmentations before the blossom search.
    pub exchange_pairs: usize,
}

impl Default for QuadOptions {
    fn default() -> Self {
        QuadOptions { method: QuadMethod::Matching, delta_weight: 2.0, max_cardinality: true, min_quality: 0.0, exchange_pairs: 4 }
    }
}

impl QuadOptions {
    /// Sets [`QuadOptions::method`].
    pub fn with_method(mut self, method: QuadMethod) -> Self {
        self.method = method;
        self
    }
    /// Sets [`QuadOptions::delta_weight`].
    pub fn with_delta_weight(mut self, w: f64) -> Self {
        self.delta_weight = w;
        self
    }
    /// Sets [`QuadOptions::max_cardinality`].
    pub fn with_max_cardinality(mut self, on: bool) -> Self {
        self.max_cardinality = on;
        self
    }
    /// Sets [`QuadOptions::exchange_pairs`].
    pub fn with_exchange_pairs(mut self, pairs: usize) -> Self {
        self.exchange_pairs = pairs;
        self
    }
    /// Sets [`QuadOptions::min_quality`].
    pub fn with_min_quality(mut self, eta: f64) -> Self {
        self.min_quality = eta;
        self
    }
    /// Checks every field; errors name it (`options.delta_weight`, `options.min_quality`).
    pub fn validate(&self) -> Result<()> {
        check_range("options.delta_weight", self.delta_weight, 0.0, 100.0)?;
        check_finite("options.min_quality", self.min_quality)?;
        if !(self.min_quality >= 0.0 && self.min_quality < 1.0) {
            return Err(Error::out_of_range("options.min_quality", self.min_quality, 0.0, 1.0));
        }
        if self.exchange_pairs > 16 {
            return Err(Error::out_of_range("options.exchange_pairs", self.exchange_pairs as f64, 0.0, 16.0));
        }
        Ok(())
    }
}

/// What [`quadrangulate`] did. Angles in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadReport {
    pub method: QuadMethod,
    /// Triangles in the input.
    pub input_triangles: usize,
    /// Input faces that were not triangles (kept unchanged).
    pub other_faces: usize,
    /// Interior edges whose removal gives a strictly convex quad with η ≥ min_quality.
    pub candidates: usize,
    /// Quads made (= removed edges).
    pub quads: usize,
    /// Triangles left unpaired: input_triangles − 2·quads.
    pub leftover_triangles: usize,
    /// 2·quads / input_triangles (1 for an empty input).
    pub merged_share: f64,
    /// Mean and minimum η over the quads made (NaN when none).
    pub quality_mean: f64,
    pub quality_min: f64,
    /// Mean δ of the removed diagonals (45° = perfectly diagonal; NaN when none).
    pub removed_delta_mean_deg: f64,
    /// Mean and maximum δ over all edges of the output mesh (0° = along the field).
    pub edge_delta_mean_deg: f64,
    pub edge_delta_max_deg: f64,
    /// Matching: augmenting paths applied (0 for greedy).
    pub augmentations: usize,
    /// Matching: weight-raising exchanges applied (see [`QuadOptions::exchange_pairs`]).
    pub exchanges: usize,
}

/// Output of [`quadrangulate`].
#[derive(Debug, Clone)]
pub struct QuadMesh {
    /// The quad-dominant mesh; vertices keep the input's indices, faces are renumbered
    /// (see [`PolyMesh::dissolve_edges`]).
    pub mesh: PolyMesh,
    /// Input edges removed (one diagonal per quad), ascending.
    pub removed_edges: Vec<u32>,
    pub report: QuadReport,
}

/// Quality η = 1 − max_k |90° − α_k| / 90° of the polygon `q` (CCW), α_k the interior corner
/// angles in degrees; 1 for a rectangle, ≤ 0 when a corner is flat or reflex.
pub fn quad_quality(q: &[DVec2; 4]) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let (p, c, n) = (q[(k + 3) % 4], q[k], q[(k + 1) % 4]);
        let (a, b) = (n - c, p - c);
        // Interior angle of a CCW polygon from the edge to the next vertex to the edge back.
        let ang = a.perp_dot(b).atan2(a.dot(b)).to_degrees();
        let ang = if ang < 0.0 { ang + 360.0 } else { ang };
        worst = worst.max((90.0 - ang).abs());
    }
    1.0 - worst / 90.0
}

/// [`quad_quality`] of a strictly convex quad (every corner in (0°, 180°)): the corner farthest
/// from 90° has the largest |cos α|, and |90° − α| = asin |cos α|, so one `asin` replaces four
/// `atan2`s.
fn convex_quad_quality(q: &[DVec2; 4]) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let (a, b) = (q[(k + 1) % 4] - q[k], q[(k + 3) % 4] - q[k]);
        let d = a.dot(b);
        worst = worst.max(d * d / (a.length_squared() * b.length_squared()));
    }
    1.0 - worst.min(1.0).sqrt().asin() / std::f64::consts::FRAC_PI_2
}

/// The quad left by removing interior edge `e` (both faces triangles), CCW, or None.
fn merged_quad(mesh: &PolyMesh, e: u32) -> Option<[DVec2; 4]> {
    let (h, t) = (2 * e, 2 * e + 1);
    let (f1, f2) = (mesh.face(h)?, mesh.face(t)?);
    if mesh.face_degree(f1) != 3 || mesh.face_degree(f2) != 3 {
        return None;
    }
    let (p, q) = (mesh.origin(h), mesh.origin(t));
    let r = mesh.origin(mesh.prev(h));
    let s = mesh.origin(mesh.prev(t));
    let [p, q, r, s] = [p, q, r, s].map(|v| mesh.position(v));
    // Triangles (p, q, r) and (q, p, s); the quad is q → r → p → s.
    Some([q, r, p, s])
}

fn strictly_convex(quad: &[DVec2; 4]) -> bool {
    (0..4).all(|k| orient(quad[(k + 3) % 4], quad[k], quad[(k + 1) % 4]) > 0.0)
}

struct Candidate {
    edge: u32,
    t1: u32,
    t2: u32,
    eta: f64,
    delta_deg: f64,
}

fn edge_delta_deg(mesh: &PolyMesh, e: u32, field: &dyn DirectionField) -> Result<f64> {
    let (a, b) = mesh.edge_vertices(e);
    let (p, q) = (mesh.position(a), mesh.position(b));
    let theta = field.angle_rad(0.5 * (p + q));
    check_finite(format_args!("field angle at the midpoint of edge {e}"), theta)?;
    let d = q - p;
    Ok(angle_deviation_rad(d.y.atan2(d.x), theta).to_degrees())
}

/// Stage 5 entry: pairs triangles of `mesh` into strictly convex quads (see the module docs).
///
/// Inputs: `mesh` (validated; triangles are paired, other faces kept); `field` the cross field
/// (radians); `options` (validated first); `progress` (cancel → `Cancelled`).
/// Output: a [`QuadMesh`]. Errors: bad options (named field), an empty mesh
/// (`InvalidArgument` on `mesh`), a non-finite field angle (`NonFinite`), `Cancelled`.
pub fn quadrangulate(mesh: &PolyMesh, field: &dyn DirectionField, options: &QuadOptions, progress: &mut Progress) -> Result<QuadMesh> {
    options.validate()?;
    if mesh.num_faces() == 0 {
        return Err(Error::invalid("mesh", "the mesh has no faces"));
    }
    // A PolyMesh is valid by construction (its constructors check, its edits keep it valid);
    // debug builds check again.
    #[cfg(debug_assertions)]
    mesh.validate().map_err(|e| Error::invalid("mesh", e.to_string()))?;
    progress.report(0.0)?;
    let nf = mesh.num_faces();
    let input_triangles = (0..nf as u32).filter(|&f| mesh.face_degree(f) == 3).count();
    // Candidates: every interior edge checked in parallel, kept in edge order.
    let found: Vec<Result<Option<Candidate>>> = (0..mesh.num_edges() as u32)
        .into_par_iter()
        .with_min_len(1024)
        .map(|e| {
            if mesh.is_boundary_edge(e) {
                return Ok(None);
            }
            let Some(quad) = merged_quad(mesh, e) else { return Ok(None) };
            if !strictly_convex(&quad) {
                return Ok(None);
            }
            let eta = convex_quad_quality(&quad);
            if !(eta > 0.0) || eta < options.min_quality {
                return Ok(None);
            }
            let delta_deg = edge_delta_deg(mesh, e, field)?;
            let (f1, f2) = mesh.edge_faces(e);
            Ok(Some(Candidate { edge: e, t1: f1, t2: f2.expect("interior edge"), eta, delta_deg }))
        })
        .collect();
    let mut cands = Vec::with_capacity(found.len() / 2);
    for c in found {
        cands.extend(c?);
    }
    progress.report(0.2)?;
    let mut mate = vec![NO; nf];
    let mut mate_edge = vec![NO; nf];
    let mut augmentations = 0;
    let mut exchanges = 0;
    match options.method {
        QuadMethod::Greedy => {
            let mut order: Vec<usize> = (0..cands.len()).collect();
            order.par_sort_unstable_by(|&a, &b| cands[b].delta_deg.total_cmp(&cands[a].delta_deg).then(cands[a].edge.cmp(&cands[b].edge)));
            greedy_pairs(&cands, &order, &mut mate, &mut mate_edge);
        }
        QuadMethod::Matching => {
            let w: Vec<f64> = cands.iter().map(|c| c.eta + options.delta_weight * c.delta_deg / 45.0).collect();
            let mut order: Vec<usize> = (0..cands.len()).collect();
            order.par_sort_unstable_by(|&a, &b| w[b].total_cmp(&w[a]).then(cands[a].edge.cmp(&cands[b].edge)));
            greedy_pairs(&cands, &order, &mut mate, &mut mate_edge);
            let greedy_mate = mate.clone();
            let adj = Adjacency::new(nf, &cands);
            let mut sub = progress.sub(0.2, 0.8);
            if options.max_cardinality && options.exchange_pairs > 0 {
                let mut w_edge = vec![0.0; mesh.num_edges()];
                for (c, &wc) in cands.iter().zip(&w) {
                    w_edge[c.edge as usize] = wc;
                }
                augmentations += cheap_augment(&adj, &w_edge, &mut mate, &mut mate_edge);
            }
            augmentations += if options.max_cardinality {
                edmonds_augment(&adj, &mut mate, &mut mate_edge, &mut sub)?
            } else {
                short_augment(&adj, &w, &mut mate, &mut mate_edge)
            };
            if options.exchange_pairs > 0 {
                let mut w_edge = vec![0.0; mesh.num_edges()];
                for (c, &wc) in cands.iter().zip(&w) {
                    w_edge[c.edge as usize] = wc;
                }
                // Exchanges start near what the augmentations changed and near unpaired
                // triangles: within `exchange_pairs` steps of them (the reach of one search).
                let mut start: Vec<bool> = (0..nf).map(|f| mate[f] != greedy_mate[f] || mate[f] == NO).collect();
                for _ in 0..options.exchange_pairs {
                    let grown: Vec<bool> =
                        (0..nf as u32).map(|f| start[f as usize] || adj.of(f).iter().any(|x| start[x.0 as usize])).collect();
                    start = grown;
                }
                exchanges = improve_by_exchange(&adj, &w_edge, options.exchange_pairs, &start, &mut mate, &mut mate_edge);
            }
        }
    }
    progress.report(0.8)?;
    if let Some(f) = (0..nf).find(|&f| mate[f] != NO && (mate[mate[f] as usize] != f as u32 || mate_edge[mate[f] as usize] != mate_edge[f]))
    {
        return Err(Error::Internal(format!("quadrangulation: triangle {f} paired inconsistently")));
    }
    let mut removed: Vec<u32> = (0..nf).filter(|&f| mate[f] != NO && (f as u32) < mate[f]).map(|f| mate_edge[f]).collect();
    removed.sort_unstable();
    let out = mesh.dissolve_edges(&removed)?;
    // Report.
    let mut cand_of = vec![NO; mesh.num_edges()];
    for (i, c) in cands.iter().enumerate() {
        cand_of[c.edge as usize] = i as u32;
    }
    let quads = removed.len();
    let (mut qsum, mut qmin, mut dsum) = (0.0, f64::INFINITY, 0.0);
    for e in &removed {
        let c = &cands[cand_of[*e as usize] as usize];
        qsum += c.eta;
        qmin = qmin.min(c.eta);
        dsum += c.delta_deg;
    }
    let deltas: Vec<Result<f64>> =
        (0..out.num_edges() as u32).into_par_iter().with_min_len(1024).map(|e| edge_delta_deg(&out, e, field)).collect();
    let (mut esum, mut emax) = (0.0, 0.0f64);
    for d in deltas {
        let d = d?;
        esum += d;
        emax = emax.max(d);
    }
    let nan_if_none = |x: f64| if quads == 0 { f64::NAN } else { x };
    let report = QuadReport {
        method: options.method,
        input_triangles,
        other_faces: nf - input_triangles,
        candidates: cands.len(),
        quads,
        leftover_triangles: input_triangles - 2 * quads,
        merged_share: if input_triangles == 0 { 1.0 } else { 2.0 * quads as f64 / input_triangles as f64 },
        quality_mean: nan_if_none(qsum / quads as f64),
        quality_min: nan_if_none(qmin),
        removed_delta_mean_deg: nan_if_none(dsum / quads as f64),
        edge_delta_mean_deg: if out.num_edges() == 0 { f64::NAN } else { esum / out.num_edges() as f64 },
        edge_delta_max_deg: emax,
        augmentations,
        exchanges,
    };
    progress.report(1.0)?;
    Ok(QuadMesh { mesh: out, removed_edges: removed, report })
}

fn greedy_pairs(cands: &[Candidate], order: &[usize], mate: &mut [u32], mate_edge: &mut [u32]) {
    for &i in order {
        let c = &cands[i];
        if mate[c.t1 as usize] == NO && mate[c.t2 as usize] == NO {
            mate[c.t1 as usize] = c.t2;
            mate[c.t2 as usize] = c.t1;
            mate_edge[c.t1 as usize] = c.edge;
            mate_edge[c.t2 as usize] = c.edge;
        }
    }
}

/// CSR adjacency of the candidate graph: neighbour, mesh edge, candidate index.
struct Adjacency {
    offsets: Vec<u32>,
    nbr: Vec<(u32, u32, u32)>,
}

impl Adjacency {
    fn new(n: usize, cands: &[Candidate]) -> Adjacency {
        let mut offsets = vec![0u32; n + 1];
        for c in cands {
            offsets[c.t1 as usize + 1] += 1;
            offsets[c.t2 as usize + 1] += 1;
        }
        for v in 0..n {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets[..n].to_vec();
        let mut nbr = vec![(0, 0, 0); 2 * cands.len()];
        for (i, c) in cands.iter().enumerate() {
            for (a, b) in [(c.t1, c.t2), (c.t2, c.t1)] {
                nbr[fill[a as usize] as usize] = (b, c.edge, i as u32);
                fill[a as usize] += 1;
            }
        }
        Adjacency { offsets, nbr }
    }
    fn of(&self, v: u32) -> &[(u32, u32, u32)] {
        &self.nbr[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }
    fn len(&self) -> usize {
        self.offsets.len() - 1
    }
}

fn pair(mate: &mut [u32], mate_edge: &mut [u32], a: u32, b: u32, e: u32) {
    mate[a as usize] = b;
    mate[b as usize] = a;
    mate_edge[a as usize] = e;
    mate_edge[b as usize] = e;
}

/// Weight-increasing augmenting paths u – a ═ b – v of length 3 until none is left.
fn short_augment(adj: &Adjacency, w: &[f64], mate: &mut [u32], mate_edge: &mut [u32]) -> usize {
    let weight_of = |a: u32, b: u32| adj.of(a).iter().filter(|x| x.0 == b).map(|x| (w[x.2 as usize], x.1)).next();
    let mut count = 0;
    let mut changed = true;
    while changed {
        changed = false;
        for u in 0..adj.len() as u32 {
            if mate[u as usize] != NO {
                continue;
            }
            let mut best: Option<(f64, u32, u32, u32, u32, u32)> = None;
            for &(a, ea, ia) in adj.of(u) {
                let b = mate[a as usize];
                if b == NO {
                    continue;
                }
                let (wab, _) = weight_of(a, b).expect("matched pair is a candidate");
                for &(v, eb, ib) in adj.of(b) {
                    if v == u || v == a || mate[v as usize] != NO {
                        continue;
                    }
                    let gain = w[ia as usize] + w[ib as usize] - wab;
                    if gain > 1e-12 && best.is_none_or(|x| gain > x.0) {
                        best = Some((gain, a, b, v, ea, eb));
                    }
                }
            }
            if let Some((_, a, b, v, ea, eb)) = best {
                pair(mate, mate_edge, u, a, ea);
                pair(mate, mate_edge, b, v, eb);
                count += 1;
                changed = true;
            }
        }
    }
    count
}

/// Before the blossom search: from every free triangle, the augmenting path that loses the least
/// weight, by a best-first search over alternating paths (loss = weight of the pairs given up −
/// weight of the pairs made; at most [`CHEAP_AUGMENT_POPS`] expansions per search), applied at
/// once. Augmentations flip every pair on their path; short, cheap ones keep the good pairs the
/// greedy step made. Paths are kept simple by checking the tree path before each step (a
/// heuristic where the graph has odd cycles; the blossom search afterwards is exact).
fn cheap_augment(adj: &Adjacency, w_edge: &[f64], mate: &mut [u32], mate_edge: &mut [u32]) -> usize {
    use std::cmp::Ordering;
    #[derive(PartialEq)]
    struct Item(f64, u32);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> Ordering {
            // Min-heap on loss, then on vertex (deterministic).
            o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
        }
    }
    let n = adj.len();
    let w_max = w_edge.iter().copied().fold(0.0, f64::max);
    // Per even vertex: best loss, the odd vertex before it and the even vertex before that.
    let mut loss = vec![f64::INFINITY; n];
    let mut via = vec![NO; n];
    let mut from = vec![NO; n];
    let mut touched: Vec<u32> = Vec::new();
    let mut heap = std::collections::BinaryHeap::new();
    let mut seen = vec![0u32; n];
    let mut stamp = 0u32;
    let mut count = 0;
    for root in 0..n as u32 {
        if mate[root as usize] != NO || adj.of(root).is_empty() {
            continue;
        }
        for &t in &touched {
            loss[t as usize] = f64::INFINITY;
            via[t as usize] = NO;
            from[t as usize] = NO;
        }
        touched.clear();
        heap.clear();
        loss[root as usize] = 0.0;
        touched.push(root);
        heap.push(Item(0.0, root));
        // Best complete path: (loss, last even vertex, free end, edge).
        let mut best: Option<(f64, u32, u32, u32)> = None;
        let mut pops = 0;
        while let Some(Item(l, x)) = heap.pop() {
            if l > loss[x as usize] {
                continue;
            }
            if best.is_some_and(|b| l - w_max >= b.0) {
                break;
            }
            pops += 1;
            if pops > CHEAP_AUGMENT_POPS {
                break;
            }
            for &(y, exy, _) in adj.of(x) {
                if y == mate[x as usize] || y == root {
                    continue;
                }
                // y and its mate must not be on the tree path to x.
                let on_path = |v: u32| {
                    let mut c = x;
                    while c != NO {
                        if c == v || via[c as usize] == v {
                            return true;
                        }
                        c = from[c as usize];
                    }
                    false
                };
                let z = mate[y as usize];
                let l_y = l - w_edge[exy as usize];
                if z == NO {
                    if !on_path(y) && best.is_none_or(|b| l_y < b.0 - 1e-12) {
                        best = Some((l_y, x, y, exy));
                    }
                    continue;
                }
                let l_z = l_y + w_edge[mate_edge[y as usize] as usize];
                if l_z < loss[z as usize] - 1e-12 && !on_path(y) && !on_path(z) {
                    if loss[z as usize] == f64::INFINITY {
                        touched.push(z);
                    }
                    loss[z as usize] = l_z;
                    via[z as usize] = y;
                    from[z as usize] = x;
                    heap.push(Item(l_z, z));
                }
            }
        }
        if let Some((_, x, y, e)) = best {
            // Flip: (x, y) pairs, then up the tree every (from, via) pairs.
            let mut steps = vec![(x, y, e)];
            let mut c = x;
            while c != root {
                let (v, f) = (via[c as usize], from[c as usize]);
                let e = adj.of(f).iter().find(|t| t.0 == v).expect("tree edge is a candidate").1;
                steps.push((f, v, e));
                c = f;
            }
            // Re-parented vertices can make the final tree path revisit one: check it is simple.
            stamp += 1;
            let mut simple = true;
            for &(a, b, _) in &steps {
                for v in [a, b] {
                    if seen[v as usize] == stamp {
                        simple = false;
                    }
                    seen[v as usize] = stamp;
                }
            }
            if simple {
                for &(a, b, e) in &steps {
                    pair(mate, mate_edge, a, b, e);
                }
                count += 1;
            }
        }
    }
    count
}

/// Expansions allowed per [`cheap_augment`] search.
const CHEAP_AUGMENT_POPS: usize = 256;

/// Passes of [`improve_by_exchange`] over all triangles.
const EXCHANGE_PASSES: usize = 2;

/// Weight-raising, cardinality-keeping exchanges of at most `max_pairs` pairs (first
/// improvement, at most [`EXCHANGE_PASSES`] passes or until a pass finds none): an alternating cycle x ═ y – a ═ b – … – x, or an
/// alternating path from a free triangle u – a ═ b – … ending at a triangle that becomes free.
fn improve_by_exchange(
    adj: &Adjacency,
    w_edge: &[f64],
    max_pairs: usize,
    start_at: &[bool],
    mate: &mut [u32],
    mate_edge: &mut [u32],
) -> usize {
    struct Dfs<'a> {
        adj: &'a Adjacency,
        w_edge: &'a [f64],
        max_pairs: usize,
        /// New pairs (cur, a, edge) of the current path.
        path: Vec<(u32, u32, u32)>,
        on_path: Vec<bool>,
    }
    impl Dfs<'_> {
        /// At `cur` (its old pair already dropped); `start` = the cycle's closing vertex or NO.
        /// Returns true when an exchange was found (left in `path`; `end` = the freed vertex).
        fn go(&mut self, mate: &[u32], mate_edge: &[u32], start: u32, cur: u32, gain: f64, end: &mut u32) -> bool {
            for &(a, ea, _) in self.adj.of(cur) {
                if a == mate[cur as usize] || self.on_path[a as usize] && a != start {
                    continue;
                }
                let g = gain + self.w_edge[ea as usize];
                if a == start {
                    if !self.path.is_empty() && g > 1e-9 {
                        self.path.push((cur, a, ea));
                        *end = NO;
                        return true;
                    }
                    continue;
                }
                let b = mate[a as usize];
                if b == NO || self.on_path[b as usize] || self.path.len() + 1 >= self.max_pairs {
                    continue;
                }
                let g = g - self.w_edge[mate_edge[a as usize] as usize];
                self.path.push((cur, a, ea));
                self.on_path[a as usize] = true;
                self.on_path[b as usize] = true;
                if start == NO && g > 1e-9 {
                    *end = b;
                    return true;
                }
                if self.go(mate, mate_edge, start, b, g, end) {
                    return true;
                }
                self.on_path[a as usize] = false;
                self.on_path[b as usize] = false;
                self.path.pop();
            }
            false
        }
    }
    let n = adj.len();
    let mut dfs = Dfs { adj, w_edge, max_pairs, path: Vec::new(), on_path: vec![false; n] };
    let mut count = 0;
    // At most EXCHANGE_PASSES passes over all triangles (each exchange raises the weight; the
    // cap limits the cost, as a pass that finds nothing searches every tree in full).
    for _pass in 0..EXCHANGE_PASSES {
        let before = count;
        for x in 0..n as u32 {
            let y = mate[x as usize];
            if !start_at[x as usize] && (y == NO || !start_at[y as usize]) {
                continue;
            }
            let (start, cur, gain) = if y == NO {
                (NO, x, 0.0)
            } else if x < y {
                (x, y, -w_edge[mate_edge[x as usize] as usize])
            } else {
                continue;
            };
            dfs.path.clear();
            dfs.on_path[x as usize] = true;
            if y != NO {
                dfs.on_path[y as usize] = true;
            }
            let mut end = NO;
            let found = dfs.go(mate, mate_edge, start, cur, gain, &mut end);
            dfs.on_path[x as usize] = false;
            if y != NO {
                dfs.on_path[y as usize] = false;
            }
            for &(_, a, _) in &dfs.path {
                dfs.on_path[a as usize] = false;
                if mate[a as usize] != NO {
                    dfs.on_path[mate[a as usize] as usize] = false;
                }
            }
            if found {
                if end != NO {
                    mate[end as usize] = NO;
                    mate_edge[end as usize] = NO;
                }
                for &(c, a, e) in &dfs.path {
                    pair(mate, mate_edge, c, a, e);
                }
                count += 1;
            }
        }
        if count == before {
            break;
        }
    }
    count
}

/// Edmonds' cardinality blossom search from every free vertex; returns augmentations made.
fn edmonds_augment(adj: &Adjacency, mate: &mut [u32], mate_edge: &mut [u32], progress: &mut Progress) -> Result<usize> {
    let n = adj.len();
    let mut s = Search {
        parent: vec![NO; n],
        base: (0..n as u32).collect(),
        label: vec![0u8; n],
        mark: vec![0u32; n],
        stamp: 0,
        touched: Vec::new(),
        queue: std::collections::VecDeque::new(),
        dead: vec![false; n],
    };
    let mut count = 0;
    let free: Vec<u32> = (0..n as u32).filter(|&v| mate[v as usize] == NO && !adj.of(v).is_empty()).collect();
    for (k, &root) in free.iter().enumerate() {
        if k % 1024 == 0 {
            progress.report(k as f64 / free.len() as f64)?;
        }
        if mate[root as usize] != NO {
            continue;
        }
        if let Some(end) = s.find_path(adj, mate, root) {
            // Flip the alternating path from `end` back to the root.
            let mut v = end;
            while v != NO {
                let pv = s.parent[v as usize];
                let ppv = mate[pv as usize];
                let e = adj.of(v).iter().find(|x| x.0 == pv).expect("tree edge is a candidate").1;
                pair(mate, mate_edge, v, pv, e);
                v = ppv;
            }
            count += 1;
        } else {
            // A failed search leaves a Hungarian tree: no later augmenting path can use its
            // vertices (Edmonds 1965), so they leave the graph. Without this every later failed
            // search would explore them again (10⁶ triangles: seconds).
            for &v in &s.touched {
                if s.label[v as usize] != 0 {
                    s.dead[v as usize] = true;
                }
            }
        }
        s.reset();
    }
    Ok(count)
}

struct Search {
    parent: Vec<u32>,
    base: Vec<u32>,
    /// 0 = unlabelled, 1 = outer (even, in the queue), 2 = inner (odd).
    label: Vec<u8>,
    mark: Vec<u32>,
    stamp: u32,
    touched: Vec<u32>,
    queue: std::collections::VecDeque<u32>,
    /// Vertices of failed searches' trees, out of the graph for good.
    dead: Vec<bool>,
}

impl Search {
    fn touch(&mut self, v: u32) {
        if self.label[v as usize] == 0 && self.parent[v as usize] == NO {
            self.touched.push(v);
        }
    }
    /// Base of the (outermost) blossom containing `v`: union-find with path halving.
    fn find(&mut self, mut v: u32) -> u32 {
        while self.base[v as usize] != v {
            let up = self.base[self.base[v as usize] as usize];
            self.base[v as usize] = up;
            v = up;
        }
        v
    }
    fn reset(&mut self) {
        for &v in &self.touched {
            self.parent[v as usize] = NO;
            self.base[v as usize] = v;
            self.label[v as usize] = 0;
        }
        self.touched.clear();
        self.queue.clear();
    }
    fn lca(&mut self, mate: &[u32], mut a: u32, mut b: u32) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.stamp = 1;
        }
        loop {
            a = self.find(a);
            self.mark[a as usize] = self.stamp;
            if mate[a as usize] == NO {
                break;
            }
            a = self.parent[mate[a as usize] as usize];
        }
        loop {
            b = self.find(b);
            if self.mark[b as usize] == self.stamp {
                return b;
            }
            b = self.parent[mate[b as usize] as usize];
        }
    }
    /// Collects the sub-blossom bases on the path from `v` up to base `b`, setting parents
    /// towards `child`.
    fn mark_path(&mut self, mate: &[u32], mut v: u32, b: u32, mut child: u32, in_blossom: &mut Vec<u32>) {
        while self.find(v) != b {
            let m = mate[v as usize];
            let (bv, bm) = (self.find(v), self.find(m));
            in_blossom.push(bv);
            in_blossom.push(bm);
            self.parent[v as usize] = child;
            child = m;
            v = self.parent[m as usize];
        }
    }
    fn find_path(&mut self, adj: &Adjacency, mate: &[u32], root: u32) -> Option<u32> {
        self.touched.push(root);
        self.label[root as usize] = 1;
        self.queue.push_back(root);
        let mut in_blossom = Vec::new();
        while let Some(v) = self.queue.pop_front() {
            for &(u, _, _) in adj.of(v) {
                if self.dead[u as usize] || self.find(v) == self.find(u) || mate[v as usize] == u {
                    continue;
                }
                if u == root || (mate[u as usize] != NO && self.parent[mate[u as usize] as usize] != NO) || self.label[u as usize] == 1 {
                    // u is outer: an odd cycle, shrink it. Every sub-blossom on the cycle joins
                    // base b; its inner vertices (singletons, as a non-trivial blossom's base is
                    // outer) become outer and are scanned.
                    let b = self.lca(mate, v, u);
                    in_blossom.clear();
                    self.mark_path(mate, v, b, u, &mut in_blossom);
                    self.mark_path(mate, u, b, v, &mut in_blossom);
                    for &y in &in_blossom {
                        if y != b {
                            self.base[y as usize] = b;
                        }
                        if self.label[y as usize] != 1 {
                            self.label[y as usize] = 1;
                            self.queue.push_back(y);
                        }
                    }
                } else if self.parent[u as usize] == NO {
                    self.touch(u);
                    self.parent[u as usize] = v;
                    self.label[u as usize] = 2;
                    let m = mate[u as usize];
                    if m == NO {
                        return Some(u);
                    }
                    self.touch(m);
                    self.label[m as usize] = 1;
                    self.queue.push_back(m);
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::ConstantField;

    fn lattice(nx: usize, ny: usize, h: f64) -> PolyMesh {
        crate::samples::triangulated_lattice(nx, ny, h).unwrap()
    }

    #[test]
    fn convex_quality_is_quad_quality() {
        let quads = [
            [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y],
            [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(3.0, 1.0), DVec2::new(1.0, 1.0)],
            [DVec2::ZERO, DVec2::new(1.0, -0.2), DVec2::new(1.3, 1.1), DVec2::new(-0.4, 0.7)],
            [DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(4.1, 0.05), DVec2::new(0.0, 0.1)],
        ];
        for q in &quads {
            assert!(strictly_convex(q));
            assert!((convex_quad_quality(q) - quad_quality(q)).abs() < 1e-12, "{q:?}");
        }
    }

    #[test]
    fn quality_of_square_and_kite() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        assert!((quad_quality(&sq) - 1.0).abs() < 1e-12);
        let flat = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0), DVec2::new(1.0, 1.0)];
        assert!(quad_quality(&flat) <= 1e-12);
        assert!(!strictly_convex(&flat));
    }

    #[test]
    fn lattice_pairs_completely_both_ways() {
        let m = lattice(8, 6, 1.0);
        let f = ConstantField::new(0.0).unwrap();
        for method in [QuadMethod::Greedy, QuadMethod::Matching] {
            let q = quadrangulate(&m, &f, &QuadOptions::default().with_method(method), &mut Progress::none()).unwrap();
            assert_eq!(q.report.leftover_triangles, 0, "{method:?}");
            assert_eq!(q.report.quads, 48);
            assert!((q.report.quality_min - 1.0).abs() < 1e-9);
            assert!((q.report.removed_delta_mean_deg - 45.0).abs() < 1e-9);
            assert!(q.report.edge_delta_max_deg < 1e-9);
            q.mesh.validate().unwrap();
        }
    }

    #[test]
    fn augmenting_path_fixes_a_bad_greedy_choice() {
        // Path of 4 triangles t0-t1-t2-t3 in a strip: greedy by weight may take (t1, t2) and
        // strand t0, t3; the blossom search must find t0-t1=t2-t3.
        let pos = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 1.0),
        ];
        // Field at 45°: the vertical edge 1-4 is the diagonal (δ = 45°) and the two square
        // diagonals are aligned (δ = 0), so both greedy orders take (t1, t2) first.
        let faces = vec![vec![0, 1, 3], vec![1, 4, 3], vec![1, 2, 4], vec![2, 5, 4]];
        let m = PolyMesh::from_polygons(pos, &faces).unwrap();
        let f = ConstantField::new(45.0).unwrap();
        let q = quadrangulate(&m, &f, &QuadOptions::default().with_delta_weight(100.0), &mut Progress::none()).unwrap();
        assert_eq!(q.report.quads, 2);
        assert_eq!(q.report.augmentations, 1);
        let g = quadrangulate(&m, &f, &QuadOptions::default().with_method(QuadMethod::Greedy), &mut Progress::none()).unwrap();
        assert_eq!(g.report.quads, 1);
        assert_eq!(g.report.leftover_triangles, 2);
        let s = quadrangulate(&m, &f, &QuadOptions::default().with_delta_weight(0.0).with_max_cardinality(false), &mut Progress::none())
            .unwrap();
        assert_eq!(s.report.quads, 2, "by η alone the two squares win");
    }
}
