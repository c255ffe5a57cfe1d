//! Stage 3 — triangulation: constrained Delaunay of the dithered samples plus the resampled
//! boundary, clipped to the target shape (docs/pipeline.md §3).
//!
//! [`triangulate`] works in four steps:
//! 1. **Boundary.** Every ring of the shape (outer CCW, holes CW) is resampled at the local
//!    spacing `boundary_spacing(p)` (mm): each original edge keeps its end corners and is split
//!    into `n = max(1, round(∫ 1/s ds))` pieces of equal `∫ 1/s ds`, so piece lengths follow the
//!    spacing. With [`TriangulationOptions::even_boundary`], one extra midpoint split of the longest
//!    piece of an odd ring makes the total boundary vertex count V_b even (T ≡ V_b mod 2, so an
//!    all-quad pairing becomes possible).
//! 2. **Samples.** Points outside the shape's bounding box are dropped at once; points closer to
//!    the boundary than `clearance · boundary_spacing(q)` (q the closest boundary point) are dropped
//!    as *close* (or *outside* if not in the shape); with clearance 0 a point exactly on a boundary
//!    piece (exact `orient2d`) is spliced into its ring and becomes a boundary vertex. Exact
//!    duplicates are merged (both inputs map to one vertex).
//! 3. **CDT.** spade's (unstable, spatially reordering) `bulk_load` of ring vertices and samples,
//!    each tagged with its insertion id, then `try_add_constraint` for every ring piece. (spade's
//!    order-preserving `bulk_load_cdt` is ~2× slower on unordered input.) The input is first put
//!    in the order spade's bulk load sorts it into (distance from the mean), in parallel, so the
//!    sequential sort inside spade finds it done; this does not change the triangulation.
//! 4. **Clip.** A flood fill over the CDT faces marks the outside: it starts at the outer face and
//!    at the face beyond every ring piece (depth 0 and the hole interiors) and never crosses a
//!    constraint edge, so it touches only outside faces; if spade had split a constraint, a full
//!    nesting-depth fill from the outer face (crossing a constraint toggles) is used. Inside faces become the
//!    [`PolyMesh`], built straight from spade's arrays (no hashing). Samples outside the shape but
//!    in its box end up in outside faces only and are counted as dropped outside. When every
//!    inner face is inside (a convex shape with every sample inside: the common case) the mesh
//!    keeps spade's indices and is filled in one parallel pass, into arrays the second thread
//!    allocated while spade's bulk load ran.
//!
//! Output vertex order is spade's (spatially coherent after its bulk load), not input order: use
//! [`Triangulation::sample_vertex`] to find a sample's vertex and [`PolyMesh::is_boundary_vertex`]
//! or [`PolyMesh::boundary_loops`] for the boundary.
//!
//! # Co-circular ties
//! spade flips an edge only when the opposite vertex lies *strictly* inside the circumcircle
//! (`robust::incircle`, exact). On exactly co-circular input (e.g. an integer grid) the diagonal
//! of each co-circular quad is whichever one the insertion sequence created first: the result is a
//! valid Delaunay triangulation (every edge passes the empty-circle test with `incircle ≤ 0`), and
//! deterministic for a given input order (the bulk load is stable), but the choice depends on
//! spade's insertion order (it inserts outward from the centre of the point set), **not** on a
//! symbolic perturbation. CGAL breaks ties by symbolic perturbation over lexicographically sorted
//! points, so on degenerate input the two can choose different diagonals: **ours does not match
//! CGAL there.** Compare with CGAL only on what ties leave unchanged (the exact-predicate Delaunay
//! check, counts T = 2V − V_b − 2 + 2H, the boundary).
//!
//! # Limits
//! At most [`MAX_POINTS`] samples; coordinates must be finite, `|x| ≤ MAX_COORDINATE` and either 0
//! or `≥ spade::MIN_ALLOWED_VALUE` in magnitude (≈ 1.8e-43).

pub mod delaunay;
pub use delaunay::{delaunay, Delaunay, MAX_DELAUNAY_POINTS};

use crate::error::{check_range, Error, Result};
use crate::mesh::{PolyMesh, NONE};
use crate::progress::Progress;
use crate::shape::{closest_on_segment, orient, TargetShape, MAX_COORDINATE};
use glam::DVec2;
use rayon::prelude::*;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation as _};
use std::sync::atomic::AtomicU32;

/// Most sample points accepted by [`triangulate`].
pub const MAX_POINTS: usize = 100_000_000;
/// Most boundary vertices the resampling may create (over all rings).
pub const MAX_BOUNDARY_VERTICES: usize = 20_000_000;
/// Default clearance, as a fraction of the local spacing: samples nearer the boundary would make
/// slivers against the boundary pieces. Kept below the dithering stage's own clearance
/// ([`crate::dithering::DEFAULT_BOUNDARY_CLEARANCE`]) so that none of its points is dropped here.
pub const DEFAULT_CLEARANCE: f64 = 0.8 * crate::dithering::DEFAULT_BOUNDARY_CLEARANCE;

/// Options of [`triangulate`] (builder methods return a modified copy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangulationOptions {
    /// Resample rings at the local spacing (default true); off: ring vertices as given.
    pub resample_boundary: bool,
    /// Make the number of boundary vertices even (default false); wanted for all-quad meshes.
    pub even_boundary: bool,
    /// Drop samples within `clearance · spacing` of the boundary; in [0, 10], default 0.5.
    pub clearance: f64,
}

impl Default for TriangulationOptions {
    fn default() -> Self {
        TriangulationOptions { resample_boundary: true, even_boundary: false, clearance: DEFAULT_CLEARANCE }
    }
}

impl TriangulationOptions {
    /// Sets [`TriangulationOptions::resample_boundary`].
    pub fn with_resample_boundary(mut self, on: bool) -> Self {
        self.resample_boundary = on;
        self
    }
    /// Sets [`TriangulationOptions::even_boundary`].
    pub fn with_even_boundary(mut self, on: bool) -> Self {
        self.even_boundary = on;
        self
    }
    /// Sets [`TriangulationOptions::clearance`] (fraction of local spacing, 0 allowed).
    pub fn with_clearance(mut self, fraction: f64) -> Self {
        self.clearance = fraction;
        self
    }
}

/// Result of [`triangulate`].
#[derive(Debug, Clone)]
pub struct Triangulation {
    /// The triangle mesh (all faces CCW triangles).
    pub mesh: PolyMesh,
    /// #points: the mesh vertex of each input point, `None` if it was dropped.
    pub sample_vertex: Vec<Option<u32>>,
    /// V_b, the number of boundary vertices.
    pub boundary_vertex_count: usize,
    /// Input points that became boundary vertices (on a ring, clearance 0).
    pub samples_on_boundary: usize,
    /// Whether the even-parity option added a split.
    pub parity_split: bool,
    /// Points outside the shape (or in a hole), dropped.
    pub dropped_outside: usize,
    /// Points inside but within the clearance of the boundary, dropped.
    pub dropped_close: usize,
    /// Points that exactly duplicated an earlier point or a boundary vertex (merged, not dropped).
    pub merged_duplicates: usize,
}

const KEEP: u32 = u32::MAX;
const OUT: u32 = u32::MAX - 1;
const NEAR: u32 = u32::MAX - 2; // within reach: needs a spacing evaluation
const CLOSE: u32 = u32::MAX - 3;
const DUP_BOUNDARY: u32 = u32::MAX - 4;

#[derive(Debug, Clone, Copy)]
struct Seg {
    a: DVec2,
    b: DVec2,
    ring: u32,
    reach: f64,
}

fn spacing_at(f: &dyn Fn(DVec2) -> f64, p: DVec2) -> Result<f64> {
    let s = f(p);
    if s.is_finite() && s > 0.0 {
        Ok(s)
    } else {
        Err(Error::invalid("boundary_spacing", format!("returned {s} at ({}, {}); must be finite and > 0 (mm)", p.x, p.y)))
    }
}

/// Resamples one ring; returns the points and, per piece, the max spacing seen on its edge.
fn resample_ring(ring: &[DVec2], sp: &dyn Fn(DVec2) -> f64, on: bool, budget: &mut usize) -> Result<(Vec<DVec2>, Vec<f64>)> {
    let n = ring.len();
    let mut pts = Vec::with_capacity(n);
    let mut smax = Vec::with_capacity(n);
    let mut cum = Vec::new();
    let mut inv = Vec::new();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let len = a.distance(b);
        let (sa, sb, sm) = (spacing_at(sp, a)?, spacing_at(sp, b)?, spacing_at(sp, 0.5 * (a + b))?);
        let k = ((4.0 * len / sa.min(sb).min(sm)).ceil() as usize).clamp(1, 4096);
        inv.clear();
        let mut edge_max = sa.max(sb).max(sm);
        for j in 0..=k {
            let s = if j == 0 {
                sa
            } else if j == k {
                sb
            } else {
                spacing_at(sp, a + (b - a) * (j as f64 / k as f64))?
            };
            edge_max = edge_max.max(s);
            inv.push(1.0 / s);
        }
        pts.push(a);
        smax.push(edge_max);
        if !on {
            continue;
        }
        cum.clear();
        cum.push(0.0);
        let dl = len / k as f64;
        for j in 0..k {
            cum.push(cum[j] + 0.5 * (inv[j] + inv[j + 1]) * dl);
        }
        let total = cum[k];
        let pieces = total.round().max(1.0);
        if pieces > *budget as f64 {
            return Err(Error::out_of_range("boundary vertex count", pieces, 3.0, MAX_BOUNDARY_VERTICES as f64));
        }
        let pieces = pieces as usize;
        *budget -= pieces;
        let mut iv = 0;
        for j in 1..pieces {
            let target = total * j as f64 / pieces as f64;
            while iv + 1 < k && cum[iv + 1] <= target {
                iv += 1;
            }
            let w = cum[iv + 1] - cum[iv];
            let frac = if w > 0.0 { ((target - cum[iv]) / w).clamp(0.0, 1.0) } else { 0.0 };
            let t = (iv as f64 + frac) / k as f64;
            let p = a + (b - a) * t;
            if Some(&p) != pts.last() && p != b {
                pts.push(p);
                smax.push(edge_max);
            }
        }
    }
    Ok((pts, smax))
}

/// Uniform grid of boundary pieces (CSR), each inserted into the cells its box ± reach overlaps.
struct SegGrid {
    origin: DVec2,
    inv_cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl SegGrid {
    fn build(segs: &[Seg], lo: DVec2, hi: DVec2, n_points: usize) -> SegGrid {
        let size = (hi - lo).max(DVec2::splat(1e-300));
        let target = (4 * segs.len() + n_points / 8).clamp(256, 1 << 22) as f64;
        let mut cell = (size.x * size.y / target).sqrt().max(size.max_element() / 4096.0);
        let span = |c: f64, s: &Seg| -> f64 {
            let w = (s.a.x - s.b.x).abs() + 2.0 * s.reach;
            let h = (s.a.y - s.b.y).abs() + 2.0 * s.reach;
            (w / c + 2.0) * (h / c + 2.0)
        };
        while segs.iter().map(|s| span(cell, s)).sum::<f64>() > (1u64 << 23) as f64 {
            cell *= 2.0;
        }
        let nx = ((size.x / cell) as usize + 1).min(1 << 13);
        let ny = ((size.y / cell) as usize + 1).min(1 << 13);
        let mut g = SegGrid { origin: lo, inv_cell: 1.0 / cell, nx, ny, start: vec![0; nx * ny + 1], items: Vec::new() };
        let ranges: Vec<(usize, usize, usize, usize)> = segs
            .iter()
            .map(|s| {
                let r = DVec2::splat(s.reach);
                let (x0, y0) = g.cell_of(s.a.min(s.b) - r);
                let (x1, y1) = g.cell_of(s.a.max(s.b) + r);
                (x0, y0, x1, y1)
            })
            .collect();
        for &(x0, y0, x1, y1) in &ranges {
            for cy in y0..=y1 {
                for cx in x0..=x1 {
                    g.start[cy * nx + cx + 1] += 1;
                }
            }
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start[..nx * ny].to_vec();
        g.items = vec![0; g.start[nx * ny] as usize];
        for (i, &(x0, y0, x1, y1)) in ranges.iter().enumerate() {
            for cy in y0..=y1 {
                for cx in x0..=x1 {
                    let c = cy * nx + cx;
                    g.items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        g
    }

    #[inline]
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) * self.inv_cell;
        ((q.x.max(0.0) as usize).min(self.nx - 1), (q.y.max(0.0) as usize).min(self.ny - 1))
    }

    #[inline]
    fn segs_at(&self, p: DVec2) -> &[u32] {
        let (cx, cy) = self.cell_of(p);
        let c = cy * self.nx + cx;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

#[inline]
fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y) && orient(a, b, p) == 0.0
}

/// Constrained Delaunay triangulation of `points` (mm) inside `shape`; see the module docs.
///
/// Inputs: `shape`; `points` #N samples, mm; `boundary_spacing(p)` the local target edge length
/// at `p`, mm (finite, > 0); `options`; `progress` (reported on this thread; cancel → `Cancelled`).
/// Outputs: a [`Triangulation`]. Errors: `NonFinite` naming `points[i]`, `OutOfRange` for too many
/// points or coordinates beyond the limits, `InvalidArgument` for a bad spacing or clearance.
pub fn triangulate(
    shape: &TargetShape,
    points: &[DVec2],
    boundary_spacing: &dyn Fn(DVec2) -> f64,
    options: &TriangulationOptions,
    progress: &mut Progress,
) -> Result<Triangulation> {
    let clearance = check_range("options.clearance", options.clearance, 0.0, 10.0)?;
    if points.len() > MAX_POINTS {
        return Err(Error::out_of_range("points.len()", points.len() as f64, 0.0, MAX_POINTS as f64));
    }
    let bad_coord = |v: f64| !(v.abs() <= MAX_COORDINATE) || (v != 0.0 && v.abs() < spade::MIN_ALLOWED_VALUE);
    if let Some(i) = points.iter().position(|p| bad_coord(p.x) || bad_coord(p.y)) {
        let p = points[i];
        for (c, v) in [("x", p.x), ("y", p.y)] {
            crate::error::check_finite(format_args!("points[{i}].{c}"), v)?;
            if bad_coord(v) {
                return Err(Error::out_of_range(format!("points[{i}].{c}"), v, -MAX_COORDINATE, MAX_COORDINATE));
            }
        }
    }
    progress.report(0.0)?;

    // 1. Boundary pieces.
    let mut budget = MAX_BOUNDARY_VERTICES;
    let mut rings: Vec<Vec<DVec2>> = Vec::with_capacity(shape.ring_count());
    let mut segs: Vec<Seg> = Vec::new();
    for r in 0..shape.ring_count() {
        let (pts, smax) = resample_ring(shape.ring(r), boundary_spacing, options.resample_boundary, &mut budget)?;
        for i in 0..pts.len() {
            segs.push(Seg { a: pts[i], b: pts[(i + 1) % pts.len()], ring: r as u32, reach: clearance * smax[i] });
        }
        rings.push(pts);
    }
    let bbox = shape.bbox();
    let max_reach = segs.iter().map(|s| s.reach).fold(0.0, f64::max);
    let grid = SegGrid::build(&segs, bbox.min - DVec2::splat(max_reach), bbox.max + DVec2::splat(max_reach), points.len());
    progress.report(0.05)?;

    // 2. Classify samples (parallel, pure geometry).
    let classify = |p: DVec2| -> u32 {
        if !bbox.contains(p) {
            return OUT;
        }
        let cand = grid.segs_at(p);
        for &s in cand {
            let sg = &segs[s as usize];
            if p == sg.a || p == sg.b {
                return if clearance > 0.0 { CLOSE } else { DUP_BOUNDARY };
            }
        }
        for &s in cand {
            let sg = &segs[s as usize];
            if on_segment(sg.a, sg.b, p) {
                return if clearance > 0.0 { CLOSE } else { s };
            }
        }
        if clearance > 0.0 {
            for &s in cand {
                let sg = &segs[s as usize];
                if closest_on_segment(sg.a, sg.b, p).distance(p) < sg.reach {
                    return NEAR;
                }
            }
        }
        KEEP
    };
    let mut codes: Vec<u32> = points.par_iter().with_min_len(4096).map(|&p| classify(p + DVec2::ZERO)).collect();
    // Sequential: spacing evaluations for the few near the boundary.
    for (i, code) in codes.iter_mut().enumerate() {
        if *code == NEAR {
            let p = points[i];
            let mut close = false;
            for &s in grid.segs_at(p) {
                let sg = &segs[s as usize];
                let q = closest_on_segment(sg.a, sg.b, p);
                let d = q.distance(p);
                if d < sg.reach && d < clearance * spacing_at(boundary_spacing, q)? {
                    close = true;
                    break;
                }
            }
            *code = if close { CLOSE } else { KEEP };
        }
    }
    let mut dropped_outside = 0;
    let mut dropped_close = 0;
    let mut on_boundary: Vec<(u32, f64, u32)> = Vec::new(); // (segment, t, point)
    let mut kept: Vec<u32> = Vec::with_capacity(points.len());
    // After this loop `codes[i]` is point i's index in `kept`, or NONE.
    for (i, code) in codes.iter_mut().enumerate() {
        let c = std::mem::replace(code, NONE);
        match c {
            OUT => dropped_outside += 1,
            CLOSE => {
                if shape.contains(points[i]) {
                    dropped_close += 1
                } else {
                    dropped_outside += 1
                }
            }
            KEEP | DUP_BOUNDARY => {
                *code = kept.len() as u32;
                kept.push(i as u32)
            }
            s => {
                let sg = &segs[s as usize];
                let d = sg.b - sg.a;
                on_boundary.push((s, (points[i] - sg.a).dot(d) / d.length_squared(), i as u32));
            }
        }
    }
    progress.report(0.1)?;

    // Splice on-boundary samples into their rings.
    on_boundary.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut spliced: Vec<Vec<DVec2>> = rings.iter().map(|r| Vec::with_capacity(r.len())).collect();
    let mut boundary_sample: Vec<(u32, u32, u32)> = Vec::new(); // (point, ring, index in ring)
    let mut merged_duplicates = 0;
    {
        let mut k = 0;
        for (s, sg) in segs.iter().enumerate() {
            let ring = &mut spliced[sg.ring as usize];
            ring.push(sg.a);
            while k < on_boundary.len() && on_boundary[k].0 as usize == s {
                let p = points[on_boundary[k].2 as usize] + DVec2::ZERO;
                if *ring.last().unwrap() == p {
                    merged_duplicates += 1;
                } else {
                    ring.push(p);
                }
                boundary_sample.push((on_boundary[k].2, sg.ring, (ring.len() - 1) as u32));
                k += 1;
            }
        }
    }
    let samples_on_boundary = boundary_sample.len();
    // Even parity.
    let mut parity_split = false;
    let vb: usize = spliced.iter().map(|r| r.len()).sum();
    if options.even_boundary && vb % 2 == 1 {
        let r = spliced.iter().position(|r| r.len() % 2 == 1).expect("an odd total has an odd ring");
        let ring = &spliced[r];
        let n = ring.len();
        let i = (0..n)
            .max_by(|&i, &j| ring[i].distance_squared(ring[(i + 1) % n]).total_cmp(&ring[j].distance_squared(ring[(j + 1) % n])))
            .unwrap();
        let m = 0.5 * (ring[i] + ring[(i + 1) % n]);
        spliced[r].insert(i + 1, m);
        for bs in boundary_sample.iter_mut() {
            if bs.1 as usize == r && bs.2 as usize > i {
                bs.2 += 1;
            }
        }
        parity_split = true;
    }

    // 3. CDT input: rings then kept samples, each carrying its insertion id.
    let mut ring_start = Vec::with_capacity(spliced.len());
    let n_ring: usize = spliced.iter().map(|r| r.len()).sum();
    let n_ins = n_ring + kept.len();
    let mut verts: Vec<Vx> = Vec::with_capacity(n_ins);
    for ring in &spliced {
        let s = verts.len();
        ring_start.push(s);
        verts.extend(ring.iter().enumerate().map(|(k, p)| Vx { p: Point2::new(p.x, p.y), id: (s + k) as u32 }));
    }
    verts.extend(kept.iter().enumerate().map(|(k, &i)| {
        let p = points[i as usize] + DVec2::ZERO;
        Vx { p: Point2::new(p.x, p.y), id: (n_ring + k) as u32 }
    }));
    // spade's unstable bulk load reorders vertices spatially (much faster than the stable one on
    // unordered input); the id maps back. Its first step, a sequential sort, is done here in
    // parallel (spade's own sort then finds the order done).
    presort_for_bulk_load(&mut verts);
    // spade's bulk load is sequential: meanwhile the other thread allocates (and page-faults) the
    // arrays of the mesh when the shape makes the no-compaction build likely.
    let likely_whole = shape.ring_count() == 1 && is_convex_ring(&spliced[0]);
    let (cdt, buffers) = rayon::join(|| Cdt::bulk_load(verts), || likely_whole.then(|| WholeBuffers::new(n_ins)));
    let mut cdt: Cdt = cdt.map_err(|e| Error::Internal(format!("spade rejected the input: {e:?}")))?;
    let mut spade_of = spade_index_of_insertions(&cdt, n_ins);
    let mut merged_samples = 0;
    if cdt.num_vertices() != n_ins {
        // Slow path, only with exact duplicates: point every dropped copy at the kept one.
        let mut ins: Vec<DVec2> = spliced.iter().flatten().copied().collect();
        ins.extend(kept.iter().map(|&i| points[i as usize] + DVec2::ZERO));
        let groups = duplicate_groups(&ins);
        for g in groups {
            let keep = g
                .iter()
                .map(|&k| spade_of[k as usize])
                .find(|&s| s != NONE)
                .ok_or_else(|| Error::Internal("duplicate group lost".into()))?;
            for &k in &g {
                spade_of[k as usize] = keep;
            }
            merged_samples += g.iter().filter(|&&k| k as usize >= n_ring).count() - (g[0] as usize >= n_ring) as usize;
        }
        if let Some(k) = spade_of.iter().position(|&s| s == NONE) {
            return Err(Error::Internal(format!("vertex {k} vanished from the CDT")));
        }
    }
    for (r, ring) in spliced.iter().enumerate() {
        let s = ring_start[r];
        for j in 0..ring.len() {
            let (a, b) = (spade_of[s + j], spade_of[s + (j + 1) % ring.len()]);
            if a != b
                && cdt.try_add_constraint(FixedVertexHandle::from_index(a as usize), FixedVertexHandle::from_index(b as usize)).is_empty()
            {
                return Err(Error::Internal(format!("boundary constraint {r}:{j} conflicts with another (touching rings?)")));
            }
        }
    }
    progress.report(0.8)?;

    // 4. Flood fill + mesh.
    // Seeds of the outside region: the face right of every ring piece (the domain is left of
    // each ring edge). `None` (fall back to a parity fill from the outer face) if spade split a
    // constraint at a vertex it found on it.
    let mut seeds = Some(Vec::with_capacity(n_ring));
    for (r, ring) in spliced.iter().enumerate() {
        let s = ring_start[r];
        for j in 0..ring.len() {
            let (a, b) = (spade_of[s + j], spade_of[s + (j + 1) % ring.len()]);
            match cdt.get_edge_from_neighbors(FixedVertexHandle::from_index(a as usize), FixedVertexHandle::from_index(b as usize)) {
                Some(d) if seeds.is_some() => seeds.as_mut().unwrap().push(d.rev().face().fix().index() as u32),
                _ => seeds = None,
            }
        }
    }
    let (mesh, vmap) = match seeds.as_deref() {
        Some(seeds) if !force_general_path() && only_outer_face_outside(&cdt, seeds) => {
            mesh_from_whole_cdt(&cdt, buffers.unwrap_or_else(|| WholeBuffers::new(0)))
        }
        seeds => mesh_from_cdt(&cdt, seeds)?,
    };
    progress.report(0.95)?;

    let to_vertex = |ins: usize| -> u32 { vmap[spade_of[ins] as usize] };
    let mut sample_vertex: Vec<Option<u32>> = codes
        .par_iter()
        .with_min_len(CHUNK)
        .map(|&k| match k {
            NONE => None,
            k => Some(to_vertex(n_ring + k as usize)).filter(|&v| v != NONE),
        })
        .collect();
    for &(p, r, j) in &boundary_sample {
        sample_vertex[p as usize] = Some(to_vertex(ring_start[r as usize] + j as usize));
    }
    // Kept samples in no inside face (outside the shape but in its box).
    dropped_outside += (0..kept.len()).into_par_iter().with_min_len(CHUNK).filter(|&k| to_vertex(n_ring + k) == NONE).count();
    merged_duplicates += merged_samples;
    let boundary_vertex_count = mesh.boundary_vertex_count();
    if boundary_vertex_count != n_ring {
        return Err(Error::Internal(format!("boundary has {boundary_vertex_count} vertices, expected {n_ring}")));
    }
    progress.report(1.0)?;
    Ok(Triangulation {
        mesh,
        sample_vertex,
        boundary_vertex_count,
        samples_on_boundary,
        parity_split,
        dropped_outside,
        dropped_close,
        merged_duplicates,
    })
}

/// `positions` as spade vertices tagged with their index (−0 turned into +0, the same point to
/// spade), in the order spade's bulk load sorts into ([`presort_for_bulk_load`]).
pub(crate) fn presorted_vertices(positions: &[DVec2]) -> Vec<Vx> {
    let mut verts: Vec<Vx> =
        positions.par_iter().enumerate().map(|(i, p)| Vx { p: Point2::new(p.x + 0.0, p.y + 0.0), id: i as u32 }).collect();
    presort_for_bulk_load(&mut verts);
    verts
}

/// Sorts `verts` the way spade's bulk load will (descending distance from the mean of the
/// positions in this order, ties by x then y). Only a speed-up: spade sorts again (sequentially,
/// with a costly comparison, and in O(n) when the order is already right), so the triangulation
/// does not depend on this order; the mean is spade's formula, so the two orders agree unless
/// rounding of the mean (taken over a different order) swaps two points at nearly equal distance.
/// A radix sort on the distance's bits (distance² ≥ 0 orders like its bits), stable, so equal
/// distances stay in input order until their run is put in spade's (x, y) order.
pub(crate) fn presort_for_bulk_load(verts: &mut Vec<Vx>) {
    if verts.len() < 2 {
        return;
    }
    let sum = verts.iter().fold((0.0f64, 0.0f64), |s, v| (s.0 + v.p.x, s.1 + v.p.y));
    let f = 1.0 / verts.len() as f64;
    let c = (sum.0 * f, sum.1 * f);
    // Ascending key = descending distance².
    let key = |p: Point2<f64>| {
        let (dx, dy) = (c.0 - p.x, c.1 - p.y);
        !(dx * dx + dy * dy).to_bits()
    };
    let mut a: Vec<(u64, u32)> = verts.par_iter().with_min_len(CHUNK).enumerate().map(|(i, v)| (key(v.p), i as u32)).collect();
    let mut b = vec![(0u64, 0u32); a.len()];
    const BITS: u32 = 11;
    let mut count = vec![0usize; 1 << BITS];
    for pass in 0..64u32.div_ceil(BITS) {
        let shift = pass * BITS;
        count.iter_mut().for_each(|c| *c = 0);
        for &(k, _) in &a {
            count[((k >> shift) & ((1 << BITS) - 1)) as usize] += 1;
        }
        if count.contains(&a.len()) {
            continue; // every key shares this digit
        }
        let mut sum = 0;
        for c in count.iter_mut() {
            let n = *c;
            *c = sum;
            sum += n;
        }
        for &item in &a {
            let d = ((item.0 >> shift) & ((1 << BITS) - 1)) as usize;
            b[count[d]] = item;
            count[d] += 1;
        }
        std::mem::swap(&mut a, &mut b);
    }
    drop(b);
    // Coordinates are finite and carry no −0 (see the callers), so total_cmp is spade's partial_cmp.
    let mut s = 0;
    while s < a.len() {
        let mut e = s + 1;
        while e < a.len() && a[e].0 == a[s].0 {
            e += 1;
        }
        if e - s > 1 {
            a[s..e].sort_by(|x, y| {
                let (px, py) = (verts[x.1 as usize].p, verts[y.1 as usize].p);
                px.x.total_cmp(&py.x).then(px.y.total_cmp(&py.y)).then(x.1.cmp(&y.1))
            });
        }
        s = e;
    }
    *verts = a.par_iter().with_min_len(CHUNK).map(|&(_, i)| verts[i as usize]).collect();
}

/// For each insertion id, its spade vertex index (`NONE` for duplicates spade merged away).
fn spade_index_of_insertions(cdt: &Cdt, n_ins: usize) -> Vec<u32> {
    use std::sync::atomic::Ordering::Relaxed;
    let out: Vec<AtomicU32> = (0..n_ins).map(|_| AtomicU32::new(NONE)).collect();
    (0..cdt.num_vertices()).into_par_iter().with_min_len(1 << 14).for_each(|k| {
        out[cdt.vertex(FixedVertexHandle::from_index(k)).data().id as usize].store(k as u32, Relaxed);
    });
    out.into_iter().map(AtomicU32::into_inner).collect()
}

/// Groups of inserted indices with identical positions (each sorted, only groups of ≥ 2).
fn duplicate_groups(verts: &[DVec2]) -> Vec<Vec<u32>> {
    let mut order: Vec<u32> = (0..verts.len() as u32).collect();
    let key = |i: u32| verts[i as usize];
    order.par_sort_unstable_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.x.total_cmp(&kb.x).then(ka.y.total_cmp(&kb.y)).then(a.cmp(&b))
    });
    let mut groups = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && key(order[j]) == key(order[i]) {
            j += 1;
        }
        if j - i > 1 {
            groups.push(order[i..j].to_vec());
        }
        i = j;
    }
    groups
}

/// A CDT vertex: position and insertion id.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Vx {
    pub(crate) p: Point2<f64>,
    pub(crate) id: u32,
}

impl spade::HasPosition for Vx {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

type Cdt = ConstrainedDelaunayTriangulation<Vx>;

#[cfg(test)]
thread_local! {
    static FORCE_GENERAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static FAST_PATHS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Tests: compare [`mesh_from_whole_cdt`] with the general [`mesh_from_cdt`].
#[inline]
fn force_general_path() -> bool {
    #[cfg(test)]
    return FORCE_GENERAL.with(|f| f.get());
    #[cfg(not(test))]
    false
}

/// Is the outer face the whole outside? True when every flood seed is the outer face and every
/// convex-hull edge is a constraint (the flood fill from the outer face then crosses nothing), as
/// for a convex shape with all samples inside.
fn only_outer_face_outside(cdt: &Cdt, seeds: &[u32]) -> bool {
    cdt.num_inner_faces() > 0 && seeds.iter().all(|&f| f == 0) && cdt.convex_hull().all(|d| d.is_constraint_edge())
}

/// [`mesh_from_cdt`] when every inner face is inside: no compaction. Half-edge h = d ^ flip(d/2)
/// for spade's directed edge d (flip when the outer face is left of 2e, so 2e always has a face;
/// only convex-hull edges can flip, so the flips are a small bitset filled from the hull), faces
/// shift by one (spade's face 0 is the outer face), vertices keep spade's indices, and the outer
/// face's loop is the boundary loop. One parallel pass over the half-edges fills origin, next,
/// prev and face, and scatters each face's half-edge (written once, by its largest directed edge)
/// and each vertex's smallest outgoing half-edge (an atomic minimum, so independent of the
/// schedule); boundary vertices then take their boundary half-edge. The same mesh as
/// [`mesh_from_cdt`] would build, bit for bit.
fn mesh_from_whole_cdt(cdt: &Cdt, buffers: WholeBuffers) -> (PolyMesh, Vec<u32>) {
    use spade::handles::FixedDirectedEdgeHandle;
    use std::sync::atomic::Ordering::Relaxed;
    let nde = cdt.num_directed_edges();
    let nv = cdt.num_vertices();
    let nf = cdt.num_all_faces() - 1;
    #[cfg(test)]
    FAST_PATHS.with(|c| c.set(c.get() + 1));
    let edge = |d: usize| -> FixedDirectedEdgeHandle { cdt.fixed_directed_edges().nth(d).expect("directed edge index in range") };
    // Outer-face directed edges of the hull; flip their edge when that is the even one.
    let outer: Vec<usize> = cdt.convex_hull().map(|d| if d.face().is_outer() { d.fix().index() } else { d.rev().fix().index() }).collect();
    let mut flip = vec![0u64; (nde / 2).div_ceil(64)];
    for &d in &outer {
        if d & 1 == 0 {
            flip[d >> 7] |= 1 << ((d >> 1) & 63);
        }
    }
    let map = |d: usize| (d ^ ((flip[d >> 7] >> ((d >> 1) & 63)) & 1) as usize) as u32;
    let WholeBuffers { mut positions, mut origin, mut next, mut prev, mut face, mut face_he, mut vertex_he } = buffers;
    positions.resize(nv, DVec2::ZERO);
    positions.par_chunks_mut(CHUNK).enumerate().for_each(|(c, out)| {
        for (k, q) in out.iter_mut().enumerate() {
            let p = cdt.vertex(FixedVertexHandle::from_index(c * CHUNK + k)).position();
            *q = DVec2::new(p.x, p.y);
        }
    });
    for v in [&mut origin, &mut next, &mut prev, &mut face] {
        v.resize(nde, 0);
    }
    // Fresh buffers hold NONE everywhere.
    let reset = |v: &mut Vec<AtomicU32>, n: usize| {
        v.truncate(n);
        v.resize_with(n, || AtomicU32::new(NONE));
    };
    reset(&mut face_he, nf);
    reset(&mut vertex_he, nv);
    origin
        .par_chunks_mut(CHUNK)
        .zip(next.par_chunks_mut(CHUNK))
        .zip(prev.par_chunks_mut(CHUNK))
        .zip(face.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (((o, n), p), f))| {
            // Identity map here (h = d); the few entries the flips change are rewritten below.
            let start = c * CHUNK;
            for (k, de) in cdt.directed_edges().skip(start).take(o.len()).enumerate() {
                let d = start + k;
                let v = de.from().fix().index();
                o[k] = v as u32;
                let (dn, dp) = (de.next().fix().index(), de.prev().fix().index());
                n[k] = dn as u32;
                p[k] = dp as u32;
                let g = de.face().fix().index();
                f[k] = NONE;
                if g != 0 {
                    f[k] = (g - 1) as u32;
                    // The largest directed edge of the face, as in `mesh_from_cdt`.
                    if d > dn && d > dp {
                        face_he[g - 1].store(d as u32, Relaxed);
                    }
                }
                let slot = &vertex_he[v];
                if (d as u32) < slot.load(Relaxed) {
                    slot.fetch_min(d as u32, Relaxed);
                }
            }
        });
    // Flipped hull edges: rewrite every entry that is, or links to, one of their half-edges, and
    // the half-edge of each face along them. (Only hull vertices have outgoing flipped
    // half-edges, and each takes its boundary half-edge next.)
    for &o_d in &outer {
        let e = o_d >> 1;
        if (flip[e >> 6] >> (e & 63)) & 1 == 0 {
            continue;
        }
        for d in [2 * e, 2 * e + 1] {
            let de = cdt.directed_edge(edge(d));
            for a in [d, de.next().fix().index(), de.prev().fix().index()] {
                let da = cdt.directed_edge(edge(a));
                let h = map(a) as usize;
                origin[h] = da.from().fix().index() as u32;
                next[h] = map(da.next().fix().index());
                prev[h] = map(da.prev().fix().index());
                let g = da.face().fix().index();
                face[h] = if g == 0 { NONE } else { (g - 1) as u32 };
                if g != 0 {
                    let m = a.max(da.next().fix().index()).max(da.prev().fix().index());
                    face_he[g - 1].store(map(m), Relaxed);
                }
            }
        }
    }
    // The boundary half-edge of each boundary vertex, as in `mesh_from_cdt`.
    for &d in &outer {
        let h = map(d);
        vertex_he[cdt.directed_edge(edge(d)).from().fix().index()].store(h, Relaxed);
    }
    let face_he: Vec<u32> = face_he.into_iter().map(AtomicU32::into_inner).collect();
    let vertex_he: Vec<u32> = vertex_he.into_iter().map(AtomicU32::into_inner).collect();
    let vmap = (0..nv as u32).collect();
    (PolyMesh::from_raw_parts(positions, origin, next, prev, face, face_he, vertex_he), vmap)
}

/// Block size of the parallel passes over mesh arrays (even, so both half-edges of an edge share
/// a block).
const CHUNK: usize = 1 << 14;

/// The arrays [`mesh_from_whole_cdt`] fills, allocated with every page touched (so the page
/// faults are paid here, on a thread that would otherwise idle during spade's bulk load) for up
/// to `n` vertices: at most 3n − 3 edges and 2n faces.
struct WholeBuffers {
    positions: Vec<DVec2>,
    origin: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    face: Vec<u32>,
    face_he: Vec<AtomicU32>,
    vertex_he: Vec<AtomicU32>,
}

impl WholeBuffers {
    fn new(n: usize) -> WholeBuffers {
        let nh = 6 * n;
        // Zeroed (lazily mapped) memory with one write per page: the kernel's page fault and
        // clearing happen here, the mesh pass overwrites every element anyway.
        let touched = || {
            let mut v = vec![0u32; nh];
            for i in (0..nh).step_by(1024) {
                v[i] = NONE;
            }
            v
        };
        let atomics = |len: usize| (0..len).map(|_| AtomicU32::new(NONE)).collect::<Vec<_>>();
        WholeBuffers {
            positions: vec![DVec2::ZERO; n],
            origin: touched(),
            next: touched(),
            prev: touched(),
            face: touched(),
            face_he: atomics(2 * n),
            vertex_he: atomics(n),
        }
    }
}

/// Is the ring convex (no right turn; the outer ring is counter-clockwise)?
fn is_convex_ring(ring: &[DVec2]) -> bool {
    let n = ring.len();
    n >= 3 && (0..n).all(|i| orient(ring[i], ring[(i + 1) % n], ring[(i + 2) % n]) >= 0.0)
}

/// Clips the CDT to the faces of odd constraint-crossing depth and converts them to a
/// [`PolyMesh`]. Returns the mesh and the map spade vertex → mesh vertex (`NONE` if unused).
fn mesh_from_cdt(cdt: &Cdt, seeds: Option<&[u32]>) -> Result<(PolyMesh, Vec<u32>)> {
    const USED: u32 = NONE - 1;
    let nde = cdt.num_directed_edges();
    let nfa = cdt.num_all_faces();
    let nv = cdt.num_vertices();
    let mut de_next = vec![0u32; nde];
    let mut de_face = vec![0u32; nde];
    let mut de_from = vec![0u32; nde];
    for d in cdt.directed_edges() {
        let i = d.fix().index();
        de_next[i] = d.next().fix().index() as u32;
        de_face[i] = d.face().fix().index() as u32;
        de_from[i] = d.from().fix().index() as u32;
    }
    let mut is_c = vec![false; nde / 2];
    for u in cdt.undirected_edges() {
        if u.is_constraint_edge() {
            is_c[u.fix().index()] = true;
        }
    }
    let mut face_edge = vec![NONE; nfa];
    for (d, &f) in de_face.iter().enumerate() {
        face_edge[f as usize] = d as u32;
    }
    // Flood fill, state 1 = outside, 2 = inside.
    let mut state;
    if let Some(seeds) = seeds {
        // Fast path: grow the outside region from the outer face and the far side of every ring
        // piece without crossing constraints; it touches only outside faces.
        state = vec![2u8; nfa];
        let mut stack: Vec<u32> = Vec::with_capacity(seeds.len() + 1);
        stack.push(0);
        state[0] = 1;
        for &f in seeds {
            if state[f as usize] == 2 {
                state[f as usize] = 1;
                stack.push(f);
            }
        }
        while let Some(f) = stack.pop() {
            let d0 = face_edge[f as usize];
            if d0 == NONE {
                continue;
            }
            let mut d = d0;
            loop {
                if !is_c[(d >> 1) as usize] {
                    let g = de_face[(d ^ 1) as usize] as usize;
                    if state[g] == 2 {
                        state[g] = 1;
                        stack.push(g as u32);
                    }
                }
                d = de_next[d as usize];
                if d == d0 {
                    break;
                }
            }
        }
    } else {
        // General path: nesting-depth parity from the outer face (crossing a constraint toggles).
        state = vec![0u8; nfa];
        let mut stack = vec![0u32];
        state[0] = 1;
        while let Some(f) = stack.pop() {
            let s = state[f as usize];
            let d0 = face_edge[f as usize];
            if d0 == NONE {
                continue;
            }
            let mut d = d0;
            loop {
                let g = de_face[(d ^ 1) as usize] as usize;
                let t = if is_c[(d >> 1) as usize] { 3 - s } else { s };
                if state[g] == 0 {
                    state[g] = t;
                    stack.push(g as u32);
                } else if state[g] != t {
                    return Err(Error::Internal("inside/outside flood fill is inconsistent (crossing constraints?)".into()));
                }
                d = de_next[d as usize];
                if d == d0 {
                    break;
                }
            }
        }
    }
    let inside = |f: u32| state[f as usize] == 2;
    let mut fmap = vec![NONE; nfa];
    let mut nf = 0u32;
    for f in 0..nfa {
        if inside(f as u32) {
            fmap[f] = nf;
            nf += 1;
        }
    }
    // Edge map: nh0[e] = new half-edge of spade directed edge 2e (2k or 2k+1 so 2k is interior).
    let mut nh0 = vec![NONE; nde / 2];
    let mut vmap = vec![NONE; nv];
    let mut ne = 0u32;
    for e in 0..nde / 2 {
        let (i0, i1) = (inside(de_face[2 * e]), inside(de_face[2 * e + 1]));
        if i0 || i1 {
            nh0[e] = 2 * ne + (!i0) as u32;
            ne += 1;
            vmap[de_from[2 * e] as usize] = USED;
            vmap[de_from[2 * e + 1] as usize] = USED;
        }
    }
    // Used vertices keep spade's (spatially coherent) order.
    let mut nvk = 0u32;
    let mut positions = Vec::with_capacity(nv);
    for (m, v) in vmap.iter_mut().zip(cdt.vertices()) {
        if *m == USED {
            *m = nvk;
            nvk += 1;
            let p = v.position();
            positions.push(DVec2::new(p.x, p.y));
        }
    }
    let nh = 2 * ne as usize;
    let mut origin = vec![0u32; nh];
    let mut next = vec![NONE; nh];
    let mut prev = vec![NONE; nh];
    let mut face = vec![NONE; nh];
    let map = |d: u32| nh0[(d >> 1) as usize] ^ (d & 1);
    for e in 0..nde / 2 {
        if nh0[e] == NONE {
            continue;
        }
        for d in [2 * e as u32, 2 * e as u32 + 1] {
            let h = map(d) as usize;
            origin[h] = vmap[de_from[d as usize] as usize];
            let f = de_face[d as usize];
            if inside(f) {
                face[h] = fmap[f as usize];
                let n = map(de_next[d as usize]);
                next[h] = n;
                prev[n as usize] = h as u32;
            }
        }
    }
    crate::mesh::link_boundary_half_edges(&face, &mut next, &mut prev);
    let mut face_he = vec![NONE; nf as usize];
    for f in 0..nfa {
        if fmap[f] != NONE {
            face_he[fmap[f] as usize] = map(face_edge[f]);
        }
    }
    let mut vertex_he = vec![NONE; nvk as usize];
    for h in 0..nh {
        let v = origin[h] as usize;
        if vertex_he[v] == NONE || face[h] == NONE {
            vertex_he[v] = h as u32;
        }
    }
    Ok((PolyMesh::from_raw_parts(positions, origin, next, prev, face, face_he, vertex_he), vmap))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The no-compaction fast path builds exactly the mesh of the general path.
    #[test]
    fn whole_cdt_fast_path_matches_the_general_path() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let shapes = [TargetShape::square(10.0).unwrap(), TargetShape::circle(DVec2::new(5.0, 5.0), 5.0, 64).unwrap()];
        for (k, shape) in shapes.iter().enumerate() {
            let b = shape.bbox();
            let pts: Vec<DVec2> =
                (0..3000).map(|_| b.min + b.size() * DVec2::new(rng.random(), rng.random())).filter(|p| shape.contains(*p)).collect();
            let run = |force: bool| {
                FORCE_GENERAL.with(|f| f.set(force));
                let o = TriangulationOptions::default().with_clearance(0.0);
                let t = triangulate(shape, &pts, &|_| 0.4, &o, &mut Progress::none()).unwrap();
                FORCE_GENERAL.with(|f| f.set(false));
                t
            };
            let before = FAST_PATHS.with(|c| c.get());
            let (fast, general) = (run(false), run(true));
            assert_eq!(FAST_PATHS.with(|c| c.get()), before + 1, "shape {k}: the fast path was taken once");
            fast.mesh.validate().unwrap();
            assert_eq!(fast.mesh, general.mesh, "shape {k}");
            assert_eq!(fast.sample_vertex, general.sample_vertex, "shape {k}");
        }
    }
}
