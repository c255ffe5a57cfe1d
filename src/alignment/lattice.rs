//! Lattice remeshing for [`super::align`] (see the module docs there, "Lattice remeshing").
//!
//! A position field (Jakob et al. 2015, "Instant Field-Aligned Meshes") gives every vertex v a
//! lattice origin q_v: the local square lattice {q_v + h_v(i·d1 + j·d2)} of pitch h_v = the
//! target spacing, oriented by the cross field. The vertices are replaced by the lattice nodes
//! they are nearest to (one vertex per node), vacant nodes are filled, and the result is
//! re-triangulated (constrained Delaunay, boundary loops as constraints).

use super::Kind;
use crate::error::{Error, Result};
use crate::mesh::NONE;
use crate::shape::TargetShape;
use crate::triangulation::Vx;
use glam::DVec2;
use rayon::prelude::*;
use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{ConstrainedDelaunayTriangulation, Triangulation as _};

/// Nodes closer than this many pitches are the same node (distinct nodes are one pitch apart).
pub(super) const SAME_NODE: f64 = 0.5;
/// A vacant node is filled only if no node is nearer than this many pitches.
pub(super) const FILL_CLEARANCE: f64 = 0.75;
/// Interior nodes nearer the boundary than this many pitches are left to the boundary vertices.
pub(super) const BOUNDARY_MARGIN: f64 = 0.5;

/// The node of the lattice through `q` (frame d1, d2, pitch h) nearest to `p`.
#[inline]
pub(super) fn nearest_node(q: DVec2, p: DVec2, d1: DVec2, d2: DVec2, h: f64) -> DVec2 {
    let r = p - q;
    let inv = 1.0 / h;
    q + h * (super::round_fast(r.dot(d1) * inv) * d1 + super::round_fast(r.dot(d2) * inv) * d2)
}

/// Neighbour lists (CSR) of the mesh graph.
pub(super) struct Graph<'a> {
    pub start: &'a [u32],
    pub items: &'a [u32],
}

impl Graph<'_> {
    fn of(&self, v: usize) -> &[u32] {
        &self.items[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// Position field: lattice origins propagated breadth-first from a seed per component (the
/// lowest-index fixed vertex — a shape corner — if the component has one), then `sweeps`
/// Jacobi sweeps of Instant Meshes' smoothing (each origin moves to the mean of its
/// neighbours' lattice translates nearest to it, then to the node nearest its vertex).
pub(super) fn position_field(pos: &[DVec2], g: &Graph, frames: &[(DVec2, DVec2)], h: &[f64], kind: &[Kind], sweeps: usize) -> Vec<DVec2> {
    let n = pos.len();
    let mut q = vec![DVec2::ZERO; n];
    let mut seen = vec![false; n];
    let mut queue = std::collections::VecDeque::new();
    let seeds = (0..n).filter(|&v| kind[v] == Kind::Fixed).chain(0..n);
    for s in seeds {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        q[s] = pos[s];
        queue.push_back(s);
        while let Some(i) = queue.pop_front() {
            for &j in g.of(i) {
                let j = j as usize;
                if !seen[j] {
                    seen[j] = true;
                    let (d1, d2) = frames[j];
                    q[j] = nearest_node(q[i], pos[j], d1, d2, h[j]);
                    queue.push_back(j);
                }
            }
        }
    }
    for _ in 0..sweeps {
        q = (0..n)
            .into_par_iter()
            .with_min_len(1024)
            .map(|v| {
                let (d1, d2) = frames[v];
                let mut sum = q[v];
                let mut k = 1.0;
                for &j in g.of(v) {
                    sum += nearest_node(q[j as usize], q[v], d1, d2, h[v]);
                    k += 1.0;
                }
                nearest_node(sum / k, pos[v], d1, d2, h[v])
            })
            .collect();
    }
    q
}

/// Points in the cells of a uniform grid (intrusive lists), for "is any point within r of p".
struct Buckets {
    origin: DVec2,
    inv_cell: f64,
    cols: usize,
    rows: usize,
    head: Vec<u32>,
    next: Vec<u32>,
}

impl Buckets {
    /// A grid over `lo..hi` with cells of about `cell` (coarser if that would exceed `max_cells`).
    fn new(lo: DVec2, hi: DVec2, cell: f64, max_cells: usize) -> Buckets {
        let ext = (hi - lo).max(DVec2::splat(1e-9));
        let cell = cell.max((ext.x * ext.y / max_cells as f64).sqrt()).max(1e-12);
        let cols = ((ext.x / cell).ceil() as usize).max(1);
        let rows = ((ext.y / cell).ceil() as usize).max(1);
        Buckets { origin: lo, inv_cell: 1.0 / cell, cols, rows, head: vec![NONE; cols * rows], next: Vec::new() }
    }
    fn cell(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) * self.inv_cell;
        // Clamped to ≥ 0 first, so truncation is the floor (NaN casts to 0).
        let c = (q.x.max(0.0) as usize).min(self.cols - 1);
        let r = (q.y.max(0.0) as usize).min(self.rows - 1);
        (c, r)
    }
    /// Inserts point `id` (ids are inserted in order 0, 1, 2, …).
    fn insert(&mut self, p: DVec2, id: u32) {
        debug_assert_eq!(id as usize, self.next.len());
        let (c, r) = self.cell(p);
        let k = r * self.cols + c;
        self.next.push(self.head[k]);
        self.head[k] = id;
    }
    fn any_within(&self, pts: &[DVec2], p: DVec2, r: f64) -> bool {
        self.any_within_where(pts, p, r, |_| true)
    }
    /// Is any point `k` with `keep(k)` within `r` of `p`? The cell of `p` is looked at first
    /// (where a hit nearly always is), then the others.
    fn any_within_where(&self, pts: &[DVec2], p: DVec2, r: f64, keep: impl Fn(u32) -> bool) -> bool {
        let r2 = r * r;
        let hit_in = |cell: usize| {
            let mut k = self.head[cell];
            while k != NONE {
                if pts[k as usize].distance_squared(p) < r2 && keep(k) {
                    return true;
                }
                k = self.next[k as usize];
            }
            false
        };
        let (c0, r0) = self.cell(p);
        if hit_in(r0 * self.cols + c0) {
            return true;
        }
        let (lo, hi) = (self.cell(p - DVec2::splat(r)), self.cell(p + DVec2::splat(r)));
        for row in lo.1..=hi.1 {
            for col in lo.0..=hi.0 {
                if (col, row) != (c0, r0) && hit_in(row * self.cols + col) {
                    return true;
                }
            }
        }
        false
    }
}

/// The remeshed triangle mesh, with every vertex's spacing and cross angle.
pub(super) struct Remeshed {
    pub pos: Vec<DVec2>,
    pub tris: Vec<[u32; 3]>,
    /// `adj[t][k]`: the triangle across side (tris[t][k], tris[t][k+1]), `NONE` on the boundary.
    pub adj: Vec<[u32; 3]>,
    pub kind: Vec<Kind>,
    pub h: Vec<f64>,
    pub angles: Vec<f64>,
    /// Interior vertices that shared a node with an earlier one.
    pub merged: usize,
    /// Interior vertices whose node was within the boundary margin.
    pub dropped: usize,
    /// Vacant nodes filled.
    pub added: usize,
}

/// Replaces the interior vertices of a triangle mesh by lattice nodes (see the module docs) and
/// re-triangulates. Per input vertex: `frames` the cross arms, `h` the spacing, `angles` the
/// cross angle; `loops`: the mesh's boundary loops (mesh to the left). Boundary vertices are
/// kept where they are (their `kind` carried over). A node takes the cross of the vertex it
/// comes from (a filled node that of the node it was found from) and the spacing where it is.
/// `alongside` runs on another thread during the (single-threaded) bulk load of the nodes.
#[allow(clippy::too_many_arguments)]
pub(super) fn remesh<F: FnOnce() + Send>(
    pos: &[DVec2],
    g: &Graph,
    kind: &[Kind],
    loops: &[Vec<u32>],
    shape: &TargetShape,
    frames: &[(DVec2, DVec2)],
    h: &[f64],
    angles: &[f64],
    spacing: &dyn Fn(DVec2) -> Result<f64>,
    sweeps: usize,
    alongside: F,
) -> Result<Remeshed> {
    let n = pos.len();
    let is_boundary = |v: usize| kind[v] != Kind::Interior;
    // The bucket grids and the boundary vertices are set up while the position field's
    // (sequential) breadth-first pass runs.
    let (q, (mut buckets, mut all_nodes, mut new_of, mut out_pos, mut out_h, mut out_src)) = rayon::join(
        || position_field(pos, g, frames, h, kind, sweeps),
        || {
            let (h_min, h_max) = h.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
            let (mut lo, mut hi) = (pos[0], pos[0]);
            for &p in pos {
                lo = lo.min(p);
                hi = hi.max(p);
            }
            let pad = DVec2::splat(h_max);
            // Cells of half the median pitch: a query then scans a few cells wherever the
            // pitch is within a few times the median (at h_min cells would make coarse
            // regions scan hundreds).
            let mut hs = h.to_vec();
            let mid = hs.len() / 2;
            let h_med = *hs.select_nth_unstable_by(mid, f64::total_cmp).1;
            let grid = || Buckets::new(lo - pad, hi + pad, (SAME_NODE * h_med).max(SAME_NODE * h_min), 4 * n + 1024);
            let mut buckets = grid();
            // New vertex set: boundary vertices first, in index order.
            let mut new_of = vec![NONE; n];
            let mut out_pos: Vec<DVec2> = Vec::with_capacity(n);
            let mut out_h: Vec<f64> = Vec::with_capacity(n);
            let mut out_src: Vec<u32> = Vec::with_capacity(n);
            for v in 0..n {
                if is_boundary(v) {
                    new_of[v] = out_pos.len() as u32;
                    buckets.insert(pos[v], out_pos.len() as u32);
                    out_pos.push(pos[v]);
                    out_h.push(h[v]);
                    out_src.push(v as u32);
                }
            }
            (buckets, grid(), new_of, out_pos, out_h, out_src)
        },
    );
    let (mut merged, mut dropped) = (0, 0);
    // Interior vertices move to their nodes; one vertex per node.
    let nodes: Vec<DVec2> = (0..n).into_par_iter().map(|v| nearest_node(q[v], pos[v], frames[v].0, frames[v].1, h[v])).collect();
    let inside: Vec<bool> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| !is_boundary(v) && shape.signed_distance(nodes[v]) <= -BOUNDARY_MARGIN * h[v])
        .collect();
    // A vertex's node is taken iff a boundary vertex or an earlier vertex's accepted node lies
    // within SAME_NODE·h of it. Both only grow, so in parallel first: 1 = a boundary vertex is
    // that near (all of `buckets` now), 2 = some earlier vertex's node is, 3 = neither (free);
    // only 2 needs the query in order.
    for (v, &c) in nodes.iter().enumerate() {
        all_nodes.insert(c, v as u32);
    }
    let status: Vec<u8> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| {
            if !inside[v] {
                return 0;
            }
            let r = SAME_NODE * h[v];
            if buckets.any_within(&out_pos, nodes[v], r) {
                1
            } else if all_nodes.any_within_where(&nodes, nodes[v], r, |u| (u as usize) < v && inside[u as usize]) {
                2
            } else {
                3
            }
        })
        .collect();
    drop(all_nodes);
    let mut interior_start = out_pos.len();
    for v in 0..n {
        if is_boundary(v) {
            continue;
        }
        let c = nodes[v];
        if !inside[v] {
            dropped += 1;
            continue;
        }
        let taken = match status[v] {
            1 => true,
            2 => buckets.any_within(&out_pos, c, SAME_NODE * h[v]),
            _ => false,
        };
        if taken {
            merged += 1;
            continue;
        }
        new_of[v] = out_pos.len() as u32;
        buckets.insert(c, out_pos.len() as u32);
        out_pos.push(c);
        out_h.push(spacing(c)?);
        out_src.push(v as u32);
    }
    // Vacant nodes: the four lattice neighbours of every interior node, breadth first.
    // Candidate k of node i (d1, d2, −d1, −d2) is `c + h·d`. Occupancy only grows, so whether
    // the nodes placed so far already occupy it is found in parallel first (bit k of `occupied`).
    let (first, placed) = (interior_start, out_pos.len());
    let arms = |src: u32| {
        let (d1, d2) = frames[src as usize];
        [d1, d2, -d1, -d2]
    };
    let occupied: Vec<u8> = (first..placed)
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let (c, hc) = (out_pos[i], out_h[i]);
            arms(out_src[i])
                .iter()
                .enumerate()
                .fold(0u8, |m, (k, &d)| m | ((buckets.any_within(&out_pos, c + hc * d, FILL_CLEARANCE * hc) as u8) << k))
        })
        .collect();
    let mut added = 0;
    let cap = 2 * n + 16;
    while interior_start < out_pos.len() && added < cap {
        let i = interior_start;
        let (c, src, hc) = (out_pos[i], out_src[i], out_h[i]);
        let pre = if i < placed { occupied[i - first] } else { 0 };
        interior_start += 1;
        for (k, d) in arms(src).into_iter().enumerate() {
            let cand = c + hc * d;
            // Occupied at the node's own pitch first (cheap, and true for nearly every
            // candidate), then at the candidate's.
            if pre & (1 << k) != 0 || buckets.any_within(&out_pos, cand, FILL_CLEARANCE * hc) {
                continue;
            }
            let hk = spacing(cand)?;
            if !(shape.signed_distance(cand) <= -BOUNDARY_MARGIN * hk) || buckets.any_within(&out_pos, cand, FILL_CLEARANCE * hk) {
                continue;
            }
            buckets.insert(cand, out_pos.len() as u32);
            out_pos.push(cand);
            out_h.push(hk);
            out_src.push(src);
            added += 1;
        }
    }
    let loops: Vec<Vec<u32>> = loops.iter().map(|l| l.iter().map(|&v| new_of[v as usize]).collect()).collect();
    let (tris, adj) = constrained_delaunay(&out_pos, &loops, alongside)?;
    // Compact: nodes that ended up outside every kept face (between a boundary chord and its
    // ring) are dropped.
    let mut used = vec![false; out_pos.len()];
    for t in &tris {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut remap = vec![NONE; out_pos.len()];
    let mut pos2 = Vec::with_capacity(out_pos.len());
    let mut h2 = Vec::with_capacity(out_pos.len());
    let mut angles2 = Vec::with_capacity(out_pos.len());
    for (i, &u) in used.iter().enumerate() {
        if u {
            remap[i] = pos2.len() as u32;
            pos2.push(out_pos[i]);
            h2.push(out_h[i]);
            angles2.push(angles[out_src[i] as usize]);
        } else {
            dropped += 1;
        }
    }
    let mut kind2 = vec![Kind::Interior; pos2.len()];
    for v in 0..n {
        if is_boundary(v) {
            let nv = remap[new_of[v] as usize];
            if nv == NONE {
                return Err(Error::Internal(format!("boundary vertex {v} lost in the lattice remesh")));
            }
            kind2[nv as usize] = match kind[v] {
                Kind::Slide(a, b) => Kind::Slide(remap[new_of[a as usize] as usize], remap[new_of[b as usize] as usize]),
                k => k,
            };
        }
    }
    let tris = tris.into_par_iter().map(|t| t.map(|v| remap[v as usize])).collect();
    Ok(Remeshed { pos: pos2, tris, adj, kind: kind2, h: h2, angles: angles2, merged, dropped, added })
}

/// Triangles and, per triangle, the triangles across its three sides.
type TrisAdj = (Vec<[u32; 3]>, Vec<[u32; 3]>);

/// CCW triangles of the constrained Delaunay triangulation of `pos` with every loop edge as a
/// constraint, keeping the faces reached from the left of the loop edges without crossing one,
/// and their adjacency (`adj[t][k]`: the triangle across side (t[k], t[k+1]), `NONE` on the
/// boundary). Canonical order: each triangle starts at its least vertex, sorted. `alongside`
/// runs on another thread during spade's (single-threaded) bulk load.
fn constrained_delaunay<F: FnOnce() + Send>(pos: &[DVec2], loops: &[Vec<u32>], alongside: F) -> Result<TrisAdj> {
    // In the order spade's bulk load sorts into, in parallel (its own sort then finds it done;
    // the triangulation does not change).
    let verts = crate::triangulation::presorted_vertices(pos);
    let (cdt, ()) = rayon::join(|| ConstrainedDelaunayTriangulation::<Vx>::bulk_load(verts), alongside);
    let mut cdt = cdt.map_err(|e| Error::Internal(format!("lattice remesh: spade rejected the nodes: {e:?}")))?;
    if cdt.num_vertices() != pos.len() {
        return Err(Error::Internal("lattice remesh: coincident nodes".into()));
    }
    let mut handle = vec![0usize; pos.len()];
    let mut id_of = vec![0u32; pos.len()];
    for (k, v) in cdt.vertices().enumerate() {
        handle[v.data().id as usize] = k;
        id_of[k] = v.data().id;
    }
    for l in loops {
        for i in 0..l.len() {
            let (a, b) = (handle[l[i] as usize], handle[l[(i + 1) % l.len()] as usize]);
            let made = cdt.try_add_constraint(FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b));
            if made.len() != 1 {
                return Err(Error::Internal(format!(
                    "lattice remesh: boundary edge {} → {} is not a single constraint",
                    l[i],
                    l[(i + 1) % l.len()]
                )));
            }
        }
    }
    // Kept faces, by spade face index (index 0 is the outer face).
    let nfa = cdt.num_all_faces();
    let mut inside = vec![false; nfa];
    // Fast path: when the far side of every boundary edge is the outer face (a domain without
    // holes whose hull is its boundary), every inner face is inside.
    let mut only_outer = true;
    for l in loops {
        for i in 0..l.len() {
            let (a, b) = (handle[l[i] as usize], handle[l[(i + 1) % l.len()] as usize]);
            match cdt.get_edge_from_neighbors(FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b)) {
                Some(d) if d.rev().face().is_outer() => {}
                _ => only_outer = false,
            }
        }
    }
    if only_outer {
        inside[1..].fill(true);
    } else {
        let mut stack = Vec::new();
        for l in loops {
            for i in 0..l.len() {
                let (a, b) = (handle[l[i] as usize], handle[l[(i + 1) % l.len()] as usize]);
                let d = cdt
                    .get_edge_from_neighbors(FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b))
                    .ok_or_else(|| Error::Internal("lattice remesh: boundary edge missing".into()))?;
                let f = d.face().as_inner().ok_or_else(|| Error::Internal("lattice remesh: a boundary edge faces outwards".into()))?;
                let fi = f.fix();
                if !inside[fi.index()] {
                    inside[fi.index()] = true;
                    stack.push(fi);
                }
            }
        }
        while let Some(fi) = stack.pop() {
            for e in cdt.face(fi).adjacent_edges() {
                if e.is_constraint_edge() {
                    continue;
                }
                let g = e.rev().face().as_inner().ok_or_else(|| Error::Internal("lattice remesh: the boundary is not closed".into()))?;
                let gi = g.fix();
                if !inside[gi.index()] {
                    inside[gi.index()] = true;
                    stack.push(gi);
                }
            }
        }
    }
    // Per kept face: its spade index, its triangle and the kept spade faces across its sides
    // (side k of spade's face runs from vertex k to k + 1), rotated to start at the least vertex.
    let faces: Vec<FixedFaceHandle<InnerTag>> = cdt.fixed_inner_faces().filter(|f| inside[f.index()]).collect();
    let mut rows: Vec<([u32; 3], [u32; 3], u32)> = faces
        .par_iter()
        .with_min_len(4096)
        .map(|&f| {
            let es = cdt.face(f).adjacent_edges();
            let t = es.map(|e| id_of[e.from().fix().index()]);
            let a = es.map(|e| match e.rev().face().as_inner() {
                Some(g) if inside[g.fix().index()] => g.fix().index() as u32,
                _ => NONE,
            });
            let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
            let rot = |x: [u32; 3]| [x[k], x[(k + 1) % 3], x[(k + 2) % 3]];
            (rot(t), rot(a), f.index() as u32)
        })
        .collect();
    // A canonical order (spade's face ids depend on its insertion history; triangles are distinct).
    rows.par_sort_unstable_by_key(|r| r.0);
    let mut rank = vec![NONE; nfa];
    for (i, r) in rows.iter().enumerate() {
        rank[r.2 as usize] = i as u32;
    }
    let adj = rows.par_iter().with_min_len(4096).map(|r| r.1.map(|g| if g == NONE { NONE } else { rank[g as usize] })).collect();
    let tris = rows.into_par_iter().with_min_len(4096).map(|r| r.0).collect();
    Ok((tris, adj))
}
