//! The shared 2D polygon mesh: index-based half-edge connectivity over mixed faces.
//!
//! Every stage after triangulation (alignment, quadrangulation, medial/dual graphs, tours) works
//! on [`PolyMesh`]. It stores plain arrays, so Rust, C, C# and Python can share one shape:
//!
//! - `positions`  #V list of vertex positions, mm (`DVec2`).
//! - half-edges   #H = 2·#E; edge `e` owns half-edges `2e` and `2e + 1`, so
//!   **`twin(h) = h ^ 1`** and **`edge(h) = h >> 1`** (no twin array). For every edge, half-edge
//!   `2e` has a face; on boundary edges `2e + 1` is the boundary half-edge.
//! - per half-edge: `origin` (vertex), `next`, `prev` (within its loop), `face` ([`NONE`] for
//!   boundary half-edges, which are real half-edges linked into boundary loops by next/prev).
//! - per face: one half-edge (`face_half_edge`); the face lies to the **left** of each of its
//!   half-edges and every face is counter-clockwise (positive signed area).
//! - per vertex: one outgoing half-edge, the boundary one for boundary vertices.
//!
//! Invariants (checked by [`PolyMesh::validate`], run after every construction in debug builds):
//! twin/next/prev consistency, every half-edge in exactly one loop, manifold vertices (one fan per
//! vertex, at most one boundary gap), faces of degree ≥ 3 without repeated vertices, CCW faces,
//! every vertex used by a face, and the planar Euler relation V − E + F = C − H (C components,
//! H holes = boundary loops − C).
//!
//! Rotation around a vertex: `twin(prev(h))` is the next outgoing half-edge counter-clockwise; the
//! sector between outgoing half-edge `h` and that next one is `face(h)`.
//!
//! Editing: [`PolyMesh::merge_faces_across`] removes one interior edge in place (swap-remove:
//! the last edge and the last face take the freed indices, reported in [`Merge`]);
//! [`PolyMesh::dissolve_edges`] removes many at once by rebuilding (the path quadrangulation should
//! use for a whole matching).

use crate::error::{Error, Result};
use glam::DVec2;

/// Sentinel index: "no face" on boundary half-edges, "none" elsewhere.
pub const NONE: u32 = u32::MAX;

/// Most half-edges a mesh may hold (indices are `u32`, `NONE` is reserved).
pub const MAX_HALF_EDGES: usize = (u32::MAX - 1) as usize;

/// Faces as a flat CSR list: face `f` is `indices[offsets[f]..offsets[f + 1]]`, counter-clockwise.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FaceList {
    /// #F + 1 offsets into `indices`, starting at 0, non-decreasing.
    pub offsets: Vec<u32>,
    /// Vertex indices of all faces, concatenated.
    pub indices: Vec<u32>,
}

impl FaceList {
    /// An empty list (`offsets == [0]`).
    pub fn new() -> FaceList {
        FaceList { offsets: vec![0], indices: Vec::new() }
    }
    /// From one `Vec` per face.
    pub fn from_polygons(faces: &[Vec<u32>]) -> FaceList {
        let mut fl = FaceList::new();
        for f in faces {
            fl.push(f);
        }
        fl
    }
    /// Appends one face.
    pub fn push(&mut self, face: &[u32]) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.indices.extend_from_slice(face);
        self.offsets.push(self.indices.len() as u32);
    }
    /// Number of faces.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    /// No faces?
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Vertex indices of face `f`.
    pub fn face(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }
}

/// What [`PolyMesh::validate`] found (all counts are of live elements).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshReport {
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
    pub half_edges: usize,
    pub boundary_edges: usize,
    pub boundary_vertices: usize,
    pub boundary_loops: usize,
    /// Connected components (through edges).
    pub components: usize,
    /// Boundary loops − components (each planar component has one outer loop).
    pub holes: usize,
    /// V − E + F.
    pub euler_characteristic: i64,
    /// `face_degree_histogram[d]` = number of faces with `d` vertices.
    pub face_degree_histogram: Vec<usize>,
}

/// Index changes made by [`PolyMesh::merge_faces_across`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Merge {
    /// Index of the merged face after the call.
    pub face: u32,
    /// `(old, new)`: the former last face, renumbered into the freed slot (if any).
    pub moved_face: Option<(u32, u32)>,
    /// `(old, new)`: the former last edge, renumbered into the removed edge's slot (if any).
    pub moved_edge: Option<(u32, u32)>,
}

/// Index-based 2D half-edge mesh of mixed polygons (mm). See the module docs for the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyMesh {
    positions: Vec<DVec2>,
    he_origin: Vec<u32>,
    he_next: Vec<u32>,
    he_prev: Vec<u32>,
    he_face: Vec<u32>,
    face_he: Vec<u32>,
    vertex_he: Vec<u32>,
}

fn bad(message: String) -> Error {
    Error::invalid("faces", message)
}

/// Sign-reliable doubled signed area of a polygon: fan of exact-sign orientation determinants.
fn polygon_orientation(pts: impl Iterator<Item = DVec2>) -> f64 {
    let mut it = pts;
    let Some(p0) = it.next() else { return 0.0 };
    let Some(mut prev) = it.next() else { return 0.0 };
    let mut sum = 0.0;
    for p in it {
        sum += crate::shape::orient(p0, prev, p);
        prev = p;
    }
    sum
}

fn has_repeat(vs: &mut [u32]) -> Option<u32> {
    vs.sort_unstable();
    vs.windows(2).find(|w| w[0] == w[1]).map(|w| w[0])
}

impl PolyMesh {
    /// Builds a mesh from `positions` (#V, mm) and CCW faces (`faces`, CSR).
    ///
    /// Errors (never panics): non-finite positions (`NonFinite`), and `InvalidArgument` for
    /// malformed offsets, a face with < 3 vertices or a repeated vertex, an index out of range,
    /// a duplicate directed edge (duplicate face or inconsistent orientation), an edge shared by
    /// more than two faces, a non-manifold vertex, an unused vertex, or a clockwise/degenerate face.
    pub fn from_faces(positions: Vec<DVec2>, faces: &FaceList) -> Result<PolyMesh> {
        for (i, p) in positions.iter().enumerate() {
            crate::error::check_finite(format_args!("positions[{i}].x"), p.x)?;
            crate::error::check_finite(format_args!("positions[{i}].y"), p.y)?;
        }
        let nv = positions.len();
        let corners = Corners::new(faces, nv)?;
        let directed = DirectedEdges::new(&corners, nv)?;
        let (corner_he, he_origin, he_face) = corners.half_edges(|a, b| directed.corner(a, b));
        let (mut he_next, mut he_prev) = corners.face_links(&corner_he, he_origin.len());
        let face_he: Vec<u32> = (0..corners.faces()).map(|f| corner_he[corners.offsets[f] as usize]).collect();
        link_boundary_half_edges_checked(&he_origin, &he_face, &mut he_next, &mut he_prev)?;
        let vertex_he = vertex_half_edges(nv, &he_origin, &he_face);
        if let Some(v) = vertex_he.iter().position(|&h| h == NONE) {
            return Err(bad(format!("vertex {v} is not used by any face")));
        }
        let mesh = PolyMesh { positions, he_origin, he_next, he_prev, he_face, face_he, vertex_he };
        mesh.check_manifold_fans()?;
        for f in 0..mesh.num_faces() {
            if !(mesh.face_orientation(f as u32) > 0.0) {
                return Err(bad(format!("face {f} is clockwise or degenerate (signed area <= 0)")));
            }
        }
        mesh.debug_validate();
        Ok(mesh)
    }

    /// Fails unless one rotation around each vertex meets every outgoing half-edge (one fan).
    fn check_manifold_fans(&self) -> Result<()> {
        let out_count = self.outgoing_counts();
        for (v, &n) in out_count.iter().enumerate() {
            if self.rotation_count(v as u32, n as usize + 1) != n as usize {
                return Err(bad(format!("vertex {v} is non-manifold (its faces form more than one fan)")));
            }
        }
        Ok(())
    }

    /// Outgoing half-edges per vertex (#V).
    fn outgoing_counts(&self) -> Vec<u32> {
        let mut out_count = vec![0u32; self.positions.len()];
        for &o in &self.he_origin {
            out_count[o as usize] += 1;
        }
        out_count
    }

    /// The mesh [`PolyMesh::from_faces`] builds from CCW triangles `tris`, given their
    /// adjacency (`adj[t][k]`: the triangle across edge (tris[t][k], tris[t][k+1]), NONE on the
    /// boundary) — the same half-edge, edge, face and vertex numbering, in `O(T)` without the
    /// checks: the caller guarantees a valid manifold triangulation (debug builds validate it).
    pub(crate) fn from_triangles_unchecked(positions: Vec<DVec2>, tris: &[[u32; 3]], adj: &[[u32; 3]]) -> PolyMesh {
        let nt = tris.len();
        // Half-edge of each corner (3t + k): edges are numbered in corner order, the corner that
        // opens an edge gets the even half-edge (as in from_faces).
        let mut corner_he = vec![NONE; 3 * nt];
        let mut he_origin = Vec::with_capacity(6 * nt / 2 + 8);
        let mut he_face = Vec::with_capacity(6 * nt / 2 + 8);
        for t in 0..nt {
            for k in 0..3 {
                let c = 3 * t + k;
                if corner_he[c] != NONE {
                    continue;
                }
                let (a, b) = (tris[t][k], tris[t][(k + 1) % 3]);
                let h = he_origin.len() as u32;
                corner_he[c] = h;
                he_origin.push(a);
                he_face.push(t as u32);
                he_origin.push(b);
                let u = adj[t][k];
                if u == NONE {
                    he_face.push(NONE);
                } else {
                    let j = (0..3).find(|&j| tris[u as usize][j] == b).expect("adjacent triangle shares the edge");
                    corner_he[3 * u as usize + j] = h + 1;
                    he_face.push(u);
                }
            }
        }
        let nh = he_origin.len();
        let mut he_next = vec![NONE; nh];
        let mut he_prev = vec![NONE; nh];
        for t in 0..nt {
            for k in 0..3 {
                let (h, n) = (corner_he[3 * t + k], corner_he[3 * t + (k + 1) % 3]);
                he_next[h as usize] = n;
                he_prev[n as usize] = h;
            }
        }
        let face_he: Vec<u32> = (0..nt).map(|t| corner_he[3 * t]).collect();
        link_boundary_half_edges(&he_face, &mut he_next, &mut he_prev);
        let vertex_he = vertex_half_edges(positions.len(), &he_origin, &he_face);
        let mesh = PolyMesh { positions, he_origin, he_next, he_prev, he_face, face_he, vertex_he };
        mesh.debug_validate();
        mesh
    }

    /// [`PolyMesh::from_faces`] with one `Vec` of vertex indices per face.
    pub fn from_polygons(positions: Vec<DVec2>, faces: &[Vec<u32>]) -> Result<PolyMesh> {
        PolyMesh::from_faces(positions, &FaceList::from_polygons(faces))
    }

    /// Assembles a mesh from raw arrays without checks (crate-internal fast paths, e.g. the
    /// triangulation); validated in debug builds.
    pub(crate) fn from_raw_parts(
        positions: Vec<DVec2>,
        he_origin: Vec<u32>,
        he_next: Vec<u32>,
        he_prev: Vec<u32>,
        he_face: Vec<u32>,
        face_he: Vec<u32>,
        vertex_he: Vec<u32>,
    ) -> PolyMesh {
        let m = PolyMesh { positions, he_origin, he_next, he_prev, he_face, face_he, vertex_he };
        m.debug_validate();
        m
    }

    fn debug_validate(&self) {
        #[cfg(debug_assertions)]
        if let Err(e) = self.validate() {
            panic!("PolyMesh invariant broken after construction: {e}");
        }
    }

    /// Number of outgoing half-edges met rotating around `v` from its half-edge (capped at `cap`).
    fn rotation_count(&self, v: u32, cap: usize) -> usize {
        let h0 = self.vertex_he[v as usize];
        let mut h = h0;
        let mut n = 0;
        loop {
            n += 1;
            h = self.he_prev[h as usize] ^ 1;
            if h == h0 || n >= cap {
                return n;
            }
        }
    }

    // ---- counts ----
    /// #V.
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }
    /// #F.
    pub fn num_faces(&self) -> usize {
        self.face_he.len()
    }
    /// #E (undirected).
    pub fn num_edges(&self) -> usize {
        self.he_origin.len() / 2
    }
    /// #H = 2·#E (boundary half-edges included).
    pub fn num_half_edges(&self) -> usize {
        self.he_origin.len()
    }

    // ---- geometry ----
    /// Vertex positions, mm (#V).
    pub fn positions(&self) -> &[DVec2] {
        &self.positions
    }
    /// Position of `v`, mm.
    pub fn position(&self, v: u32) -> DVec2 {
        self.positions[v as usize]
    }

    // ---- half-edge ops ----
    /// Start vertex of `h`.
    #[inline]
    pub fn origin(&self, h: u32) -> u32 {
        self.he_origin[h as usize]
    }
    /// End vertex of `h`.
    #[inline]
    pub fn dest(&self, h: u32) -> u32 {
        self.he_origin[(h ^ 1) as usize]
    }
    /// Next half-edge in `h`'s loop (face or boundary loop).
    #[inline]
    pub fn next(&self, h: u32) -> u32 {
        self.he_next[h as usize]
    }
    /// Previous half-edge in `h`'s loop.
    #[inline]
    pub fn prev(&self, h: u32) -> u32 {
        self.he_prev[h as usize]
    }
    /// Opposite half-edge: `h ^ 1`.
    #[inline]
    pub fn twin(h: u32) -> u32 {
        h ^ 1
    }
    /// Edge of `h`: `h >> 1`.
    #[inline]
    pub fn edge_of(h: u32) -> u32 {
        h >> 1
    }
    /// Face left of `h`, `None` on boundary half-edges.
    #[inline]
    pub fn face(&self, h: u32) -> Option<u32> {
        let f = self.he_face[h as usize];
        (f != NONE).then_some(f)
    }
    /// Raw face array (#H, [`NONE`] = boundary).
    pub fn half_edge_faces(&self) -> &[u32] {
        &self.he_face
    }
    /// The half-edge `2e` of edge `e` (always has a face).
    #[inline]
    pub fn edge_half_edge(e: u32) -> u32 {
        2 * e
    }
    /// End points of edge `e`: (origin, dest) of half-edge `2e` (its face is on the left).
    pub fn edge_vertices(&self, e: u32) -> (u32, u32) {
        (self.origin(2 * e), self.origin(2 * e + 1))
    }
    /// All edges as vertex pairs, indexed by edge.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = (u32, u32)> + '_ {
        self.he_origin.chunks_exact(2).map(|c| (c[0], c[1]))
    }
    /// The two faces of edge `e`: (face of `2e`, face of `2e + 1` or `None`).
    pub fn edge_faces(&self, e: u32) -> (u32, Option<u32>) {
        (self.he_face[2 * e as usize], self.face(2 * e + 1))
    }

    // ---- faces ----
    /// One half-edge of face `f`.
    pub fn face_half_edge(&self, f: u32) -> u32 {
        self.face_he[f as usize]
    }
    /// The half-edges of face `f`, CCW from [`PolyMesh::face_half_edge`].
    pub fn face_half_edges(&self, f: u32) -> LoopIter<'_> {
        self.loop_from(self.face_he[f as usize])
    }
    /// Half-edges of the loop (face or boundary) through `h`, from `h`.
    pub fn loop_from(&self, h: u32) -> LoopIter<'_> {
        LoopIter { mesh: self, start: h, cur: h, done: false }
    }
    /// Vertices of face `f`, CCW.
    pub fn face_vertices(&self, f: u32) -> impl Iterator<Item = u32> + '_ {
        self.face_half_edges(f).map(|h| self.origin(h))
    }
    /// Number of vertices (= edges) of face `f`.
    pub fn face_degree(&self, f: u32) -> usize {
        self.face_half_edges(f).count()
    }
    /// Signed area of face `f`, mm² (positive: CCW).
    pub fn face_area(&self, f: u32) -> f64 {
        let pts: Vec<DVec2> = self.face_vertices(f).map(|v| self.position(v)).collect();
        crate::shape::signed_area(&pts)
    }
    /// Area centroid of face `f`, mm.
    pub fn face_centroid(&self, f: u32) -> DVec2 {
        let pts: Vec<DVec2> = self.face_vertices(f).map(|v| self.position(v)).collect();
        let o = pts[0];
        let (mut a, mut c) = (0.0, DVec2::ZERO);
        for i in 1..pts.len() - 1 {
            let (p, q) = (pts[i] - o, pts[i + 1] - o);
            let w = p.perp_dot(q);
            a += w;
            c += w * (p + q);
        }
        if a.abs() > 0.0 {
            o + c / (3.0 * a)
        } else {
            pts.iter().copied().sum::<DVec2>() / pts.len() as f64
        }
    }
    fn face_orientation(&self, f: u32) -> f64 {
        polygon_orientation(self.face_vertices(f).map(|v| self.position(v)))
    }
    /// `histogram[d]` = number of faces of degree `d`.
    pub fn face_degree_histogram(&self) -> Vec<usize> {
        let mut hist = Vec::new();
        for f in 0..self.num_faces() as u32 {
            let d = self.face_degree(f);
            if hist.len() <= d {
                hist.resize(d + 1, 0);
            }
            hist[d] += 1;
        }
        hist
    }

    // ---- vertices ----
    /// The outgoing half-edge of `v` (the boundary one for boundary vertices).
    pub fn vertex_half_edge(&self, v: u32) -> u32 {
        self.vertex_he[v as usize]
    }
    /// Outgoing half-edges of `v` in CCW order, starting with [`PolyMesh::vertex_half_edge`]; the
    /// sector from entry `i` to entry `i + 1` is `face(entry i)` (the exterior first at boundary vertices).
    pub fn outgoing(&self, v: u32) -> OutgoingIter<'_> {
        let h = self.vertex_he[v as usize];
        OutgoingIter { mesh: self, start: h, cur: h, done: false }
    }
    /// One-ring neighbours of `v`, in the order of [`PolyMesh::outgoing`].
    pub fn one_ring(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.outgoing(v).map(|h| self.dest(h))
    }
    /// Number of edges at `v`.
    pub fn vertex_degree(&self, v: u32) -> usize {
        self.outgoing(v).count()
    }
    /// Is `h` a boundary half-edge (no face)?
    #[inline]
    pub fn is_boundary_half_edge(&self, h: u32) -> bool {
        self.he_face[h as usize] == NONE
    }
    /// Is edge `e` on the boundary (one face)?
    #[inline]
    pub fn is_boundary_edge(&self, e: u32) -> bool {
        self.he_face[2 * e as usize + 1] == NONE
    }
    /// Is `v` on the boundary?
    #[inline]
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.is_boundary_half_edge(self.vertex_he[v as usize])
    }
    /// Number of boundary vertices V_b.
    pub fn boundary_vertex_count(&self) -> usize {
        use rayon::prelude::*;
        (0..self.num_vertices() as u32).into_par_iter().with_min_len(1 << 14).filter(|&v| self.is_boundary_vertex(v)).count()
    }

    /// Boundary loops as vertex lists with the mesh to the **left** (outer loops CCW, holes CW,
    /// like [`crate::shape::TargetShape`]), no closing vertex. Order: by smallest half-edge.
    pub fn boundary_loops(&self) -> Vec<Vec<u32>> {
        let mut seen = vec![false; self.num_half_edges()];
        let mut loops = Vec::new();
        for h in (1..self.num_half_edges() as u32).step_by(2) {
            if seen[h as usize] || !self.is_boundary_half_edge(h) {
                continue;
            }
            let mut lp = Vec::new();
            let mut g = h;
            loop {
                seen[g as usize] = true;
                // walking prev reverses the loop: dest of each half-edge in reverse order
                lp.push(self.dest(g));
                g = self.prev(g);
                if g == h {
                    break;
                }
            }
            loops.push(lp);
        }
        loops
    }

    /// V − E + F.
    pub fn euler_characteristic(&self) -> i64 {
        self.num_vertices() as i64 - self.num_edges() as i64 + self.num_faces() as i64
    }

    /// Faces as CSR (for export and rebuilds); face `f` starts at its [`PolyMesh::face_half_edge`].
    pub fn to_faces(&self) -> FaceList {
        let mut fl = FaceList { offsets: Vec::with_capacity(self.num_faces() + 1), indices: Vec::with_capacity(self.num_half_edges()) };
        fl.offsets.push(0);
        for f in 0..self.num_faces() as u32 {
            fl.indices.extend(self.face_vertices(f));
            fl.offsets.push(fl.indices.len() as u32);
        }
        fl
    }

    /// Faces as four indices each, the fourth equal to the third for a triangle (the layout of
    /// RhinoCommon's `MeshFace`); face `f` starts at its [`PolyMesh::face_half_edge`] as in
    /// [`PolyMesh::to_faces`]. Fails naming the first face with more than 4 vertices.
    pub fn to_faces4(&self) -> Result<Vec<[u32; 4]>> {
        let mut out = Vec::with_capacity(self.num_faces());
        let mut vs = Vec::with_capacity(4);
        for f in 0..self.num_faces() as u32 {
            vs.clear();
            vs.extend(self.face_vertices(f));
            match vs.len() {
                3 => out.push([vs[0], vs[1], vs[2], vs[2]]),
                4 => out.push([vs[0], vs[1], vs[2], vs[3]]),
                d => {
                    return Err(Error::invalid(
                        "mesh",
                        format!(
                        "face {f} has {d} vertices; four indices per face hold triangles and quads only (use the face offsets and indices)"
                    ),
                    ))
                }
            }
        }
        Ok(out)
    }

    /// [`PolyMesh::from_faces`] with four indices per face, the fourth equal to the third for a
    /// triangle (RhinoCommon's `MeshFace` layout).
    pub fn from_faces4(positions: Vec<DVec2>, faces: &[[u32; 4]]) -> Result<PolyMesh> {
        let mut fl = FaceList { offsets: Vec::with_capacity(faces.len() + 1), indices: Vec::with_capacity(4 * faces.len()) };
        fl.offsets.push(0);
        for f in faces {
            let n = if f[3] == f[2] { 3 } else { 4 };
            fl.indices.extend_from_slice(&f[..n]);
            fl.offsets.push(fl.indices.len() as u32);
        }
        PolyMesh::from_faces(positions, &fl)
    }

    /// Vertex positions as interleaved x, y, z (z = 0), mm: the layout of RhinoCommon's `Point3d`.
    pub fn positions_xyz(&self) -> Vec<f64> {
        self.positions.iter().flat_map(|p| [p.x, p.y, 0.0]).collect()
    }

    /// Removes interior edge `e`, merging its two faces into one (in place, O(face degrees)).
    ///
    /// Index changes (swap-remove): the face of half-edge `2e` survives, the other face's slot is
    /// refilled by the last face, and `e`'s slot by the last edge — see [`Merge`]. Vertices keep
    /// their indices. Fails (mesh untouched) on boundary edges, or when the faces share more than
    /// this edge's two vertices (the result would not be a simple face).
    pub fn merge_faces_across(&mut self, e: u32) -> Result<Merge> {
        if e as usize >= self.num_edges() {
            return Err(Error::out_of_range("edge", e as f64, 0.0, self.num_edges() as f64 - 1.0));
        }
        let (h, t) = (2 * e, 2 * e + 1);
        let (f1, f2) = (self.he_face[h as usize], self.he_face[t as usize]);
        if f1 == NONE || f2 == NONE {
            return Err(Error::invalid("edge", format!("edge {e} is on the boundary; it has one face")));
        }
        let (a, b) = (self.origin(h), self.origin(t));
        let v1: Vec<u32> = self.face_vertices(f1).collect();
        if self.face_vertices(f2).any(|v| v != a && v != b && v1.contains(&v)) {
            return Err(Error::invalid(
                "edge",
                format!("faces {f1} and {f2} across edge {e} share another vertex; merging would not give a simple face"),
            ));
        }
        let (hp, hn, tp, tn) = (self.prev(h), self.next(h), self.prev(t), self.next(t));
        self.he_next[hp as usize] = tn;
        self.he_prev[tn as usize] = hp;
        self.he_next[tp as usize] = hn;
        self.he_prev[hn as usize] = tp;
        let mut g = tn;
        while g != hn {
            self.he_face[g as usize] = f1;
            g = self.he_next[g as usize];
        }
        self.face_he[f1 as usize] = hn;
        if self.vertex_he[a as usize] == h {
            self.vertex_he[a as usize] = tn;
        }
        if self.vertex_he[b as usize] == t {
            self.vertex_he[b as usize] = hn;
        }
        // Swap-remove edge e.
        let last_e = (self.num_edges() - 1) as u32;
        let moved_edge = (last_e != e).then(|| {
            for k in 0..2 {
                let (old, new) = (2 * last_e + k, 2 * e + k);
                let (o, n, p, f) =
                    (self.he_origin[old as usize], self.he_next[old as usize], self.he_prev[old as usize], self.he_face[old as usize]);
                self.he_origin[new as usize] = o;
                self.he_next[new as usize] = n;
                self.he_prev[new as usize] = p;
                self.he_face[new as usize] = f;
            }
            for k in 0..2 {
                let (old, new) = (2 * last_e + k, 2 * e + k);
                let n = self.he_next[new as usize];
                let p = self.he_prev[new as usize];
                let n = if n >> 1 == last_e { 2 * e + (n & 1) } else { n };
                let p = if p >> 1 == last_e { 2 * e + (p & 1) } else { p };
                self.he_next[new as usize] = n;
                self.he_prev[new as usize] = p;
                self.he_prev[n as usize] = new;
                self.he_next[p as usize] = new;
                let f = self.he_face[new as usize];
                if f != NONE && self.face_he[f as usize] == old {
                    self.face_he[f as usize] = new;
                }
                let o = self.he_origin[new as usize] as usize;
                if self.vertex_he[o] == old {
                    self.vertex_he[o] = new;
                }
            }
            (last_e, e)
        });
        for v in [&mut self.he_origin, &mut self.he_next, &mut self.he_prev, &mut self.he_face] {
            v.truncate(2 * last_e as usize);
        }
        // Swap-remove face f2.
        let last_f = (self.num_faces() - 1) as u32;
        let mut kept = f1;
        let moved_face = (last_f != f2).then(|| {
            self.face_he[f2 as usize] = self.face_he[last_f as usize];
            let start = self.face_he[f2 as usize];
            let mut g = start;
            loop {
                self.he_face[g as usize] = f2;
                g = self.he_next[g as usize];
                if g == start {
                    break;
                }
            }
            if kept == last_f {
                kept = f2;
            }
            (last_f, f2)
        });
        self.face_he.truncate(last_f as usize);
        self.debug_validate();
        Ok(Merge { face: kept, moved_face, moved_edge })
    }

    /// A new mesh without the interior edges `edges` (each merges its two faces; chains merge
    /// several). Vertices keep their indices; faces are renumbered in order of their smallest old
    /// face. Fails if an edge is out of range or on the boundary, or a resulting face is not
    /// simple (see [`PolyMesh::from_faces`]).
    pub fn dissolve_edges(&self, edges: &[u32]) -> Result<PolyMesh> {
        let mut removed = vec![false; self.num_edges()];
        for &e in edges {
            if e as usize >= self.num_edges() {
                return Err(Error::out_of_range("edges", e as f64, 0.0, self.num_edges() as f64 - 1.0));
            }
            if self.is_boundary_edge(e) {
                return Err(Error::invalid("edges", format!("edge {e} is on the boundary")));
            }
            removed[e as usize] = true;
        }
        // The new faces as loops of old half-edges, in the order `from_faces` of the faces'
        // vertex lists would number them: faces by first visit, corners from there.
        let nh = self.num_half_edges();
        let mut seen = vec![false; nh];
        let mut corners: Vec<u32> = Vec::with_capacity(nh);
        let mut offsets: Vec<u32> = vec![0];
        let mut vs: Vec<u32> = Vec::new();
        for f in 0..self.num_faces() as u32 {
            for h0 in self.face_half_edges(f) {
                if seen[h0 as usize] || removed[(h0 >> 1) as usize] {
                    continue;
                }
                let start = corners.len();
                let mut h = h0;
                loop {
                    seen[h as usize] = true;
                    corners.push(h);
                    if corners.len() - start > nh {
                        return Err(Error::invalid("edges", "removing these edges leaves a face without a closed outline"));
                    }
                    let mut n = self.next(h);
                    let mut guard = 0;
                    while removed[(n >> 1) as usize] {
                        n = self.next(n ^ 1);
                        guard += 1;
                        if guard > nh {
                            return Err(Error::invalid("edges", "removing these edges isolates a vertex"));
                        }
                    }
                    h = n;
                    if h == h0 {
                        break;
                    }
                }
                if corners.len() - start < 3 {
                    return Err(Error::invalid("edges", "removing these edges leaves a face with fewer than 3 vertices"));
                }
                vs.clear();
                vs.extend(corners[start..].iter().map(|&h| self.origin(h)));
                if let Some(v) = has_repeat(&mut vs) {
                    return Err(Error::invalid("edges", format!("removing these edges makes a face visit vertex {v} twice")));
                }
                offsets.push(corners.len() as u32);
            }
        }
        // New half-edges: edges numbered in corner order, the first corner of an edge taking
        // the even half-edge (as `from_faces` does).
        let mut new_of = vec![NONE; nh];
        let mut he_origin = Vec::with_capacity(nh);
        for &h in &corners {
            if new_of[h as usize] != NONE {
                continue;
            }
            let k = he_origin.len() as u32;
            new_of[h as usize] = k;
            new_of[(h ^ 1) as usize] = k + 1;
            he_origin.push(self.origin(h));
            he_origin.push(self.origin(h ^ 1));
        }
        let n_new = he_origin.len();
        let mut he_face = vec![NONE; n_new];
        let mut he_next = vec![NONE; n_new];
        let mut he_prev = vec![NONE; n_new];
        let nf = offsets.len() - 1;
        let mut face_he = Vec::with_capacity(nf);
        for f in 0..nf {
            let c = &corners[offsets[f] as usize..offsets[f + 1] as usize];
            face_he.push(new_of[c[0] as usize]);
            for k in 0..c.len() {
                let (h, n) = (new_of[c[k] as usize], new_of[c[(k + 1) % c.len()] as usize]);
                he_face[h as usize] = f as u32;
                he_next[h as usize] = n;
                he_prev[n as usize] = h;
            }
        }
        // Boundary half-edges keep their loops (no removed edge is on the boundary).
        for h in 0..nh as u32 {
            if self.face(h).is_none() && !removed[(h >> 1) as usize] {
                let (a, b) = (new_of[h as usize], new_of[self.next(h) as usize]);
                if a == NONE || b == NONE {
                    return Err(Error::Internal("dissolve: a boundary half-edge lost its edge".into()));
                }
                he_next[a as usize] = b;
                he_prev[b as usize] = a;
            }
        }
        let vertex_he = vertex_half_edges(self.num_vertices(), &he_origin, &he_face);
        if let Some(v) = vertex_he.iter().position(|&h| h == NONE) {
            return Err(Error::invalid("edges", format!("removing these edges isolates vertex {v}")));
        }
        let mesh = PolyMesh { positions: self.positions.clone(), he_origin, he_next, he_prev, he_face, face_he, vertex_he };
        mesh.debug_validate();
        Ok(mesh)
    }

    /// The reference [`PolyMesh::dissolve_edges`]: the new faces' vertex lists through
    /// [`PolyMesh::from_faces`] (tests compare the two).
    #[cfg(test)]
    fn dissolve_edges_via_faces(&self, edges: &[u32]) -> Result<PolyMesh> {
        let mut removed = vec![false; self.num_edges()];
        for &e in edges {
            removed[e as usize] = true;
        }
        let mut seen = vec![false; self.num_half_edges()];
        let mut fl = FaceList::new();
        let mut face = Vec::new();
        for f in 0..self.num_faces() as u32 {
            for h0 in self.face_half_edges(f) {
                if seen[h0 as usize] || removed[(h0 >> 1) as usize] {
                    continue;
                }
                face.clear();
                let mut h = h0;
                loop {
                    seen[h as usize] = true;
                    face.push(self.origin(h));
                    let mut n = self.next(h);
                    while removed[(n >> 1) as usize] {
                        n = self.next(n ^ 1);
                    }
                    h = n;
                    if h == h0 {
                        break;
                    }
                }
                fl.push(&face);
            }
        }
        PolyMesh::from_faces(self.positions.clone(), &fl)
    }

    /// Checks every invariant listed in the module docs and reports counts.
    pub fn validate(&self) -> Result<MeshReport> {
        self.check_arrays()?;
        self.check_half_edges()?;
        let loops = self.check_loops()?;
        self.check_faces(&loops.per_face)?;
        let (boundary_edges, boundary_vertices) = self.check_vertices()?;
        let (nv, ne, nf) = (self.num_vertices(), self.num_edges(), self.num_faces());
        let components = self.components();
        let chi = nv as i64 - ne as i64 + nf as i64;
        if chi != 2 * components as i64 - loops.boundary as i64 || loops.boundary < components {
            return Err(invalid_mesh(format!(
                "Euler characteristic {chi} != 2·{components} components − {} boundary loops: not a planar domain",
                loops.boundary
            )));
        }
        Ok(MeshReport {
            vertices: nv,
            edges: ne,
            faces: nf,
            half_edges: self.num_half_edges(),
            boundary_edges,
            boundary_vertices,
            boundary_loops: loops.boundary,
            components,
            holes: loops.boundary - components,
            euler_characteristic: chi,
            face_degree_histogram: loops.face_degree_histogram,
        })
    }

    /// Array lengths agree and positions are finite.
    fn check_arrays(&self) -> Result<()> {
        let (nv, nh) = (self.positions.len(), self.he_origin.len());
        if nh % 2 != 0 || self.he_next.len() != nh || self.he_prev.len() != nh || self.he_face.len() != nh || self.vertex_he.len() != nv {
            return Err(invalid_mesh("array lengths disagree".into()));
        }
        match self.positions.iter().position(|p| !p.is_finite()) {
            Some(i) => Err(invalid_mesh(format!("position {i} is not finite"))),
            None => Ok(()),
        }
    }

    /// Per half-edge: indices in range, next/prev inverse, next starts at the end, no loop edge,
    /// next in the same face, different faces on the two sides, a face on every even half-edge.
    fn check_half_edges(&self) -> Result<()> {
        let (nv, nh, nf) = (self.positions.len(), self.he_origin.len(), self.face_he.len());
        for h in 0..nh {
            let (o, n, p, f) = (self.he_origin[h], self.he_next[h], self.he_prev[h], self.he_face[h]);
            let fail = |m: String| Err(invalid_mesh(m));
            if o as usize >= nv || n as usize >= nh || p as usize >= nh || (f != NONE && f as usize >= nf) {
                return fail(format!("half-edge {h} has an index out of range"));
            }
            if self.he_prev[n as usize] != h as u32 || self.he_next[p as usize] != h as u32 {
                return fail(format!("next/prev of half-edge {h} disagree"));
            }
            if self.he_origin[n as usize] != self.he_origin[h ^ 1] {
                return fail(format!("next of half-edge {h} does not start at its end"));
            }
            if self.he_origin[h] == self.he_origin[h ^ 1] {
                return fail(format!("half-edge {h} is a loop edge"));
            }
            if self.he_face[n as usize] != f {
                return fail(format!("half-edge {h} and its next lie in different faces"));
            }
            if f == self.he_face[h ^ 1] {
                return fail(format!("edge {} has the same face ({f}) on both sides", h / 2));
            }
            if h % 2 == 0 && f == NONE {
                return fail(format!("half-edge {h} (= 2e) has no face"));
            }
        }
        Ok(())
    }

    /// Follows every next-loop once: each half-edge lies in exactly one loop; face loops have
    /// degree ≥ 3 and no repeated vertex. Counts loops per face and boundary loops.
    fn check_loops(&self) -> Result<Loops> {
        let nh = self.he_origin.len();
        let mut seen = vec![false; nh];
        let mut loops = Loops { per_face: vec![0; self.face_he.len()], boundary: 0, face_degree_histogram: Vec::new() };
        let mut vs = Vec::new();
        for h0 in 0..nh {
            if seen[h0] {
                continue;
            }
            let mut h = h0;
            vs.clear();
            loop {
                if seen[h] {
                    return Err(invalid_mesh(format!("half-edge {h} is in more than one loop")));
                }
                seen[h] = true;
                vs.push(self.he_origin[h]);
                h = self.he_next[h] as usize;
                if h == h0 {
                    break;
                }
            }
            let f = self.he_face[h0];
            if f == NONE {
                loops.boundary += 1;
                continue;
            }
            loops.per_face[f as usize] += 1;
            let d = vs.len();
            if d < 3 {
                return Err(invalid_mesh(format!("face {f} has degree {d}")));
            }
            if let Some(v) = has_repeat(&mut vs) {
                return Err(invalid_mesh(format!("face {f} visits vertex {v} twice")));
            }
            let hist = &mut loops.face_degree_histogram;
            if hist.len() <= d {
                hist.resize(d + 1, 0);
            }
            hist[d] += 1;
        }
        Ok(loops)
    }

    /// Each face is one counter-clockwise loop through its half-edge (`loops_per_face` from
    /// [`PolyMesh::check_loops`]).
    fn check_faces(&self, loops_per_face: &[u32]) -> Result<()> {
        let nh = self.he_origin.len();
        for (f, &loops) in loops_per_face.iter().enumerate() {
            let h = self.face_he[f] as usize;
            if loops != 1 || h >= nh || self.he_face[h] != f as u32 {
                return Err(invalid_mesh(format!("face {f} is not exactly one loop through its half-edge")));
            }
            if !(self.face_orientation(f as u32) > 0.0) {
                return Err(invalid_mesh(format!("face {f} is not counter-clockwise")));
            }
        }
        Ok(())
    }

    /// Each vertex has an outgoing half-edge (the boundary one on the boundary), at most one
    /// boundary gap and one fan. Returns (boundary half-edges, boundary vertices).
    fn check_vertices(&self) -> Result<(usize, usize)> {
        let nh = self.he_origin.len();
        let out_count = self.outgoing_counts();
        let mut out_boundary = vec![0u32; self.positions.len()];
        for h in (0..nh).filter(|&h| self.he_face[h] == NONE) {
            out_boundary[self.he_origin[h] as usize] += 1;
        }
        let mut boundary_vertices = 0;
        for (v, (&n, &gaps)) in out_count.iter().zip(&out_boundary).enumerate() {
            let h = self.vertex_he[v];
            if h as usize >= nh || self.he_origin[h as usize] != v as u32 {
                return Err(invalid_mesh(format!("vertex {v} has no valid outgoing half-edge (unused vertex?)")));
            }
            if gaps > 1 {
                return Err(invalid_mesh(format!("vertex {v} is non-manifold ({gaps} boundary gaps)")));
            }
            if gaps == 1 {
                boundary_vertices += 1;
                if self.he_face[h as usize] != NONE {
                    return Err(invalid_mesh(format!("vertex {v} is on the boundary but its half-edge is interior")));
                }
            }
            if self.rotation_count(v as u32, n as usize + 1) != n as usize {
                return Err(invalid_mesh(format!("vertex {v} is non-manifold (more than one fan)")));
            }
        }
        Ok((out_boundary.iter().map(|&c| c as usize).sum(), boundary_vertices))
    }

    /// Connected components (by union-find over the edges).
    fn components(&self) -> usize {
        let nv = self.positions.len();
        let mut parent: Vec<u32> = (0..nv as u32).collect();
        fn root(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        for e in 0..self.he_origin.len() / 2 {
            let (a, b) = (root(&mut parent, self.he_origin[2 * e]), root(&mut parent, self.he_origin[2 * e + 1]));
            if a != b {
                parent[a as usize] = b;
            }
        }
        (0..nv as u32).filter(|&v| root(&mut parent, v) == v).count()
    }
}

/// What [`PolyMesh::check_loops`] counts.
struct Loops {
    /// Loops through each face's half-edges (1 in a valid mesh).
    per_face: Vec<u32>,
    /// Boundary loops.
    boundary: usize,
    /// `[d]` = faces of degree d.
    face_degree_histogram: Vec<usize>,
}

fn invalid_mesh(message: String) -> Error {
    Error::Internal(format!("invalid mesh: {message}"))
}

/// Iterator over the half-edges of one loop (see [`PolyMesh::loop_from`]).
pub struct LoopIter<'a> {
    mesh: &'a PolyMesh,
    start: u32,
    cur: u32,
    done: bool,
}

impl Iterator for LoopIter<'_> {
    type Item = u32;
    fn next(&mut self) -> Option<u32> {
        if self.done {
            return None;
        }
        let h = self.cur;
        self.cur = self.mesh.next(h);
        self.done = self.cur == self.start;
        Some(h)
    }
}

/// Iterator over a vertex's outgoing half-edges, CCW (see [`PolyMesh::outgoing`]).
pub struct OutgoingIter<'a> {
    mesh: &'a PolyMesh,
    start: u32,
    cur: u32,
    done: bool,
}

impl Iterator for OutgoingIter<'_> {
    type Item = u32;
    fn next(&mut self) -> Option<u32> {
        if self.done {
            return None;
        }
        let h = self.cur;
        self.cur = self.mesh.prev(h) ^ 1;
        self.done = self.cur == self.start;
        Some(h)
    }
}

/// Links the boundary half-edges into their loops, given the interior links: half-edges are
/// paired 2k / 2k + 1, boundary ones have face `NONE` and are the odd ones of their pair, and
/// `next` / `prev` already hold every interior link. For callers whose faces form a manifold
/// (a triangulation's); [`PolyMesh::from_faces`] uses the checked form.
pub(crate) fn link_boundary_half_edges(face: &[u32], next: &mut [u32], prev: &mut [u32]) {
    for h in (1..face.len()).step_by(2) {
        if face[h] == NONE {
            let e = next_boundary_half_edge(face, prev, h as u32).expect("a manifold triangulation's boundary rotation ends");
            next[h] = e;
            prev[e as usize] = h as u32;
        }
    }
}

/// [`link_boundary_half_edges`] for faces that may not form a manifold: fails where two
/// boundary fans meet at one vertex (`origin` names it in the message).
fn link_boundary_half_edges_checked(origin: &[u32], face: &[u32], next: &mut [u32], prev: &mut [u32]) -> Result<()> {
    for h in (1..face.len()).step_by(2) {
        if face[h] != NONE {
            continue;
        }
        let e =
            next_boundary_half_edge(face, prev, h as u32).ok_or_else(|| Error::Internal("boundary rotation did not terminate".into()))?;
        if prev[e as usize] != NONE {
            return Err(bad(format!("vertex {} is non-manifold (two boundary fans meet there)", origin[e as usize])));
        }
        next[h] = e;
        prev[e as usize] = h as u32;
    }
    Ok(())
}

/// The boundary half-edge that follows boundary half-edge `h`: found by rotating around the
/// destination of `h` through the interior faces (`twin(prev(·))`). None if the rotation does
/// not come back to the boundary within #H steps (broken links).
fn next_boundary_half_edge(face: &[u32], prev: &[u32], h: u32) -> Option<u32> {
    let mut e = h ^ 1;
    for _ in 0..=face.len() {
        e = prev[e as usize] ^ 1;
        if face[e as usize] == NONE {
            return Some(e);
        }
    }
    None
}

/// One outgoing half-edge per vertex (#V), the boundary one for boundary vertices; `NONE` for a
/// vertex no half-edge leaves.
fn vertex_half_edges(nv: usize, origin: &[u32], face: &[u32]) -> Vec<u32> {
    let mut vertex_he = vec![NONE; nv];
    for (h, &v) in origin.iter().enumerate() {
        let v = v as usize;
        if vertex_he[v] == NONE || face[h] == NONE {
            vertex_he[v] = h as u32;
        }
    }
    vertex_he
}

/// The corners of a CSR face list (corner `c` = position `c` in `indices`), checked: offsets
/// start at 0, never decrease and end at `indices.len()`; faces have ≥ 3 vertices, all in
/// range, none repeated.
struct Corners<'a> {
    offsets: &'a [u32],
    indices: &'a [u32],
    /// The face of each corner.
    face: Vec<u32>,
}

impl<'a> Corners<'a> {
    fn new(faces: &'a FaceList, nv: usize) -> Result<Corners<'a>> {
        let FaceList { offsets, indices } = faces;
        if offsets.first() != Some(&0) || *offsets.last().unwrap() as usize != indices.len() {
            return Err(bad(format!("offsets must start at 0 and end at {} (indices.len())", indices.len())));
        }
        let nc = indices.len();
        if nv >= NONE as usize || 2 * nc > MAX_HALF_EDGES {
            return Err(Error::out_of_range("faces", nc as f64, 0.0, (MAX_HALF_EDGES / 2) as f64));
        }
        let nf = offsets.len() - 1;
        let mut face = vec![0u32; nc];
        let mut scratch = Vec::new();
        for f in 0..nf {
            let (s, e) = (offsets[f] as usize, offsets[f + 1] as usize);
            if e < s {
                return Err(bad(format!("offsets decrease at face {f}")));
            }
            if e > nc {
                return Err(bad(format!("offset {e} of face {f} is past the end of indices ({nc})")));
            }
            if e - s < 3 {
                return Err(bad(format!("face {f} has {} vertices; at least 3 needed", e - s)));
            }
            if let Some(&v) = indices[s..e].iter().find(|&&v| v as usize >= nv) {
                return Err(bad(format!("face {f} uses vertex {v}, out of range (#V = {nv})")));
            }
            scratch.clear();
            scratch.extend_from_slice(&indices[s..e]);
            if let Some(v) = has_repeat(&mut scratch) {
                return Err(bad(format!("face {f} visits vertex {v} more than once")));
            }
            face[s..e].fill(f as u32);
        }
        Ok(Corners { offsets, indices, face })
    }

    fn len(&self) -> usize {
        self.indices.len()
    }

    fn faces(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The corner after `c` in its face (cyclically).
    fn next(&self, c: usize) -> usize {
        let f = self.face[c] as usize;
        if c + 1 == self.offsets[f + 1] as usize {
            self.offsets[f] as usize
        } else {
            c + 1
        }
    }

    /// The directed edge `(vertex, next vertex)` that corner `c` opens.
    fn edge(&self, c: usize) -> (u32, u32) {
        (self.indices[c], self.indices[self.next(c)])
    }

    /// Numbers the edges in corner order: the corner opening an edge gets its even half-edge,
    /// the corner of the opposite direction (`opposite(b, a)`, if any) the odd one; odd
    /// half-edges without a corner are boundary half-edges (face `NONE`). Returns the half-edge
    /// of each corner, and each half-edge's origin and face.
    fn half_edges(&self, opposite: impl Fn(u32, u32) -> Option<u32>) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
        let nc = self.len();
        let mut corner_he = vec![NONE; nc];
        let mut he_origin = Vec::with_capacity(2 * nc);
        let mut he_face = Vec::with_capacity(2 * nc);
        for c in 0..nc {
            if corner_he[c] != NONE {
                continue;
            }
            let (a, b) = self.edge(c);
            let h = he_origin.len() as u32;
            corner_he[c] = h;
            he_origin.push(a);
            he_face.push(self.face[c]);
            he_origin.push(b);
            match opposite(b, a) {
                Some(t) => {
                    corner_he[t as usize] = h + 1;
                    he_face.push(self.face[t as usize]);
                }
                None => he_face.push(NONE),
            }
        }
        (corner_he, he_origin, he_face)
    }

    /// `next` and `prev` of the `nh` half-edges for the links inside faces (boundary links are
    /// left `NONE`).
    fn face_links(&self, corner_he: &[u32], nh: usize) -> (Vec<u32>, Vec<u32>) {
        let mut he_next = vec![NONE; nh];
        let mut he_prev = vec![NONE; nh];
        for c in 0..self.len() {
            let (h, n) = (corner_he[c], corner_he[self.next(c)]);
            he_next[h as usize] = n;
            he_prev[n as usize] = h;
        }
        (he_next, he_prev)
    }
}

/// The directed corner edges grouped by origin (CSR) and sorted by destination, so that the
/// corner of edge `a → b` is found by binary search. Built only if no directed edge repeats (a
/// duplicate face, inconsistent orientation, or an edge shared by more than two faces).
struct DirectedEdges {
    start: Vec<u32>,
    /// `(destination, corner)` per directed edge.
    out: Vec<(u32, u32)>,
}

impl DirectedEdges {
    fn new(corners: &Corners, nv: usize) -> Result<DirectedEdges> {
        let mut start = vec![0u32; nv + 1];
        for &v in corners.indices {
            start[v as usize + 1] += 1;
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut out = vec![(0u32, 0u32); corners.len()];
        for c in 0..corners.len() {
            let (a, b) = corners.edge(c);
            out[fill[a as usize] as usize] = (b, c as u32);
            fill[a as usize] += 1;
        }
        let mut directed = DirectedEdges { start, out };
        for v in 0..nv {
            let (s, e) = (directed.start[v] as usize, directed.start[v + 1] as usize);
            let sl = &mut directed.out[s..e];
            sl.sort_unstable();
            if let Some(w) = sl.windows(2).find(|w| w[0].0 == w[1].0) {
                let b = w[0].0;
                let (f1, f2) = (corners.face[w[0].1 as usize], corners.face[w[1].1 as usize]);
                let msg = if directed.corner(b, v as u32).is_some() {
                    format!("edge ({v}, {b}) is shared by more than two faces (faces {f1}, {f2}, ...)")
                } else {
                    format!("directed edge {v}->{b} appears in faces {f1} and {f2} (duplicate face or inconsistent orientation)")
                };
                return Err(bad(msg));
            }
        }
        Ok(directed)
    }

    /// The corner opening the directed edge `a → b`, if any (origins up to the one being sorted
    /// are searchable while [`DirectedEdges::new`] runs; `b`'s list is searched only after it
    /// is sorted or when it was sorted earlier).
    fn corner(&self, a: u32, b: u32) -> Option<u32> {
        let sl = &self.out[self.start[a as usize] as usize..self.start[a as usize + 1] as usize];
        sl.binary_search_by_key(&b, |x| x.0).ok().map(|i| sl[i].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    /// 3 quads in a row: 8 vertices.
    fn quad_strip() -> PolyMesh {
        let p = vec![v(0., 0.), v(1., 0.), v(2., 0.), v(3., 0.), v(0., 1.), v(1., 1.), v(2., 1.), v(3., 1.)];
        PolyMesh::from_polygons(p, &[vec![0, 1, 5, 4], vec![1, 2, 6, 5], vec![2, 3, 7, 6]]).unwrap()
    }

    /// Square annulus: outer 4 corners, inner 4 corners, 4 quads.
    fn annulus() -> PolyMesh {
        let p = vec![v(0., 0.), v(3., 0.), v(3., 3.), v(0., 3.), v(1., 1.), v(2., 1.), v(2., 2.), v(1., 2.)];
        PolyMesh::from_polygons(p, &[vec![0, 1, 5, 4], vec![1, 2, 6, 5], vec![2, 3, 7, 6], vec![3, 0, 4, 7]]).unwrap()
    }

    #[test]
    fn dissolve_matches_the_face_list_rebuild() {
        let m = crate::samples::triangulated_lattice(6, 5, 1.0).unwrap();
        for step in [2u32, 3, 5] {
            let edges: Vec<u32> = (0..m.num_edges() as u32).filter(|&e| !m.is_boundary_edge(e) && e % step == 0).collect();
            // Keep a set that leaves every face with a closed outline: at most one edge per triangle.
            let mut used = vec![false; m.num_faces()];
            let pick: Vec<u32> = edges
                .into_iter()
                .filter(|&e| {
                    let (f, g) = m.edge_faces(e);
                    let g = g.unwrap();
                    if used[f as usize] || used[g as usize] {
                        return false;
                    }
                    used[f as usize] = true;
                    used[g as usize] = true;
                    true
                })
                .collect();
            let a = m.dissolve_edges(&pick).unwrap();
            let b = m.dissolve_edges_via_faces(&pick).unwrap();
            assert_eq!(a, b, "step {step}");
        }
        let a = annulus_triangles();
        let pick: Vec<u32> = (0..a.num_edges() as u32).filter(|&e| !a.is_boundary_edge(e)).take(1).collect();
        assert_eq!(a.dissolve_edges(&pick).unwrap(), a.dissolve_edges_via_faces(&pick).unwrap());
    }

    #[test]
    fn triangles_with_adjacency_build_the_same_mesh() {
        for m in [crate::samples::triangulated_lattice(7, 5, 1.0).unwrap(), annulus_triangles()] {
            let tris: Vec<[u32; 3]> = (0..m.num_faces() as u32)
                .map(|f| {
                    let v: Vec<u32> = m.face_vertices(f).collect();
                    [v[0], v[1], v[2]]
                })
                .collect();
            let adj: Vec<[u32; 3]> = (0..m.num_faces() as u32)
                .map(|f| {
                    let h: Vec<u32> = m.face_half_edges(f).collect();
                    [0, 1, 2].map(|k| m.face(h[k] ^ 1).unwrap_or(NONE))
                })
                .collect();
            let fl = FaceList { offsets: (0..=tris.len() as u32).map(|i| 3 * i).collect(), indices: tris.concat() };
            let a = PolyMesh::from_faces(m.positions().to_vec(), &fl).unwrap();
            let b = PolyMesh::from_triangles_unchecked(m.positions().to_vec(), &tris, &adj);
            assert_eq!(a, b);
            b.validate().unwrap();
        }
    }

    /// A triangulated ring (8 outer, 4 inner vertices).
    fn annulus_triangles() -> PolyMesh {
        let mut pos = Vec::new();
        for k in 0..8 {
            let a = k as f64 * std::f64::consts::TAU / 8.0;
            pos.push(3.0 * DVec2::new(a.cos(), a.sin()));
        }
        for k in 0..4 {
            let a = (k as f64 + 0.5) * std::f64::consts::TAU / 4.0;
            pos.push(DVec2::new(a.cos(), a.sin()));
        }
        let mut faces = Vec::new();
        for k in 0..8u32 {
            let (o0, o1, i) = (k, (k + 1) % 8, 8 + k / 2);
            faces.push(vec![o0, o1, if k % 2 == 1 { 8 + ((k / 2) + 1) % 4 } else { i }]);
            if k % 2 == 1 {
                faces.push(vec![o0, 8 + ((k / 2) + 1) % 4, i]);
            }
        }
        PolyMesh::from_polygons(pos, &faces).unwrap()
    }

    #[test]
    fn quad_strip_counts() {
        let m = quad_strip();
        let r = m.validate().unwrap();
        assert_eq!((r.vertices, r.edges, r.faces), (8, 10, 3));
        assert_eq!(r.euler_characteristic, 1);
        assert_eq!((r.boundary_loops, r.components, r.holes), (1, 1, 0));
        assert_eq!(r.face_degree_histogram, vec![0, 0, 0, 0, 3]);
        assert_eq!(m.boundary_loops().len(), 1);
        let lp = rotate_to_min(&m.boundary_loops()[0]);
        assert_eq!(lp, vec![0, 1, 2, 3, 7, 6, 5, 4], "outer loop CCW with the mesh on the left");
        assert!(m.is_boundary_vertex(0) && m.is_boundary_vertex(5));
        let ring: Vec<u32> = m.one_ring(5).collect();
        assert_eq!(ring.len(), 3);
        assert!(m.is_boundary_half_edge(m.vertex_half_edge(5)));
        assert_eq!(m.to_faces().face(1), &[1, 2, 6, 5]);
    }

    fn rotate_to_min(l: &[u32]) -> Vec<u32> {
        let i = (0..l.len()).min_by_key(|&i| l[i]).unwrap();
        l[i..].iter().chain(&l[..i]).copied().collect()
    }

    #[test]
    fn annulus_has_one_hole() {
        let m = annulus();
        let r = m.validate().unwrap();
        assert_eq!((r.boundary_loops, r.components, r.holes, r.euler_characteristic), (2, 1, 1, 0));
        let loops = m.boundary_loops();
        let areas: Vec<f64> =
            loops.iter().map(|l| crate::shape::signed_area(&l.iter().map(|&i| m.position(i)).collect::<Vec<_>>())).collect();
        assert_eq!(areas.iter().filter(|&&a| a > 0.0).count(), 1, "one CCW outer loop");
        assert_eq!(areas.iter().filter(|&&a| a < 0.0).count(), 1, "one CW hole loop");
        assert!((m.face_area(0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn mixed_and_merge() {
        // square split into a quad and two triangles
        let p = vec![v(0., 0.), v(2., 0.), v(2., 1.), v(0., 1.), v(3., 0.5)];
        let mut m = PolyMesh::from_polygons(p, &[vec![0, 1, 2, 3], vec![1, 4, 2]]).unwrap();
        assert_eq!(m.face_degree_histogram(), vec![0, 0, 0, 1, 1]);
        assert_eq!(m.validate().unwrap().euler_characteristic, 1);
        // two triangles -> quad
        let p = vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.), v(2., 0.), v(2., 1.)];
        let mut t = PolyMesh::from_polygons(p, &[vec![0, 1, 2], vec![0, 2, 3], vec![1, 4, 5], vec![1, 5, 2]]).unwrap();
        let diag = t.edges().position(|(a, b)| (a, b) == (0, 2) || (a, b) == (2, 0)).unwrap() as u32;
        let r = t.merge_faces_across(diag).unwrap();
        let rep = t.validate().unwrap();
        assert_eq!((rep.faces, rep.edges), (3, 8));
        assert_eq!(t.face_degree(r.face), 4);
        assert!((t.face_area(r.face) - 1.0).abs() < 1e-12);
        let diag2 = t.edges().position(|(a, b)| (a.min(b), a.max(b)) == (1, 5)).unwrap() as u32;
        let r2 = t.merge_faces_across(diag2).unwrap();
        assert_eq!(t.validate().unwrap().face_degree_histogram, vec![0, 0, 0, 0, 2]);
        assert_eq!(t.face_degree(r2.face), 4);
        // boundary edge cannot be merged
        let be = (0..t.num_edges() as u32).find(|&e| t.is_boundary_edge(e)).unwrap();
        assert!(t.merge_faces_across(be).is_err());
        assert!(m.merge_faces_across(99).is_err());
        t.validate().unwrap();
    }

    #[test]
    fn dissolve_matches_merge() {
        let p = vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.), v(2., 0.), v(2., 1.)];
        let t = PolyMesh::from_polygons(p, &[vec![0, 1, 2], vec![0, 2, 3], vec![1, 4, 5], vec![1, 5, 2]]).unwrap();
        let diags: Vec<u32> = (0..t.num_edges() as u32)
            .filter(|&e| {
                let (a, b) = t.edge_vertices(e);
                matches!((a.min(b), a.max(b)), (0, 2) | (1, 5))
            })
            .collect();
        let q = t.dissolve_edges(&diags).unwrap();
        assert_eq!(q.validate().unwrap().face_degree_histogram, vec![0, 0, 0, 0, 2]);
        // removing all interior edges merges everything into one hexagon
        let all: Vec<u32> = (0..t.num_edges() as u32).filter(|&e| !t.is_boundary_edge(e)).collect();
        let one = t.dissolve_edges(&all).unwrap();
        assert_eq!(one.num_faces(), 1);
        assert_eq!(one.face_degree(0), 6);
    }

    #[test]
    fn malformed_inputs_are_errors() {
        let p = || vec![v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.), v(2., 2.)];
        let err = |pos: Vec<DVec2>, f: &[Vec<u32>]| -> String {
            match PolyMesh::from_polygons(pos, f) {
                Err(e) => e.to_string(),
                Ok(_) => panic!("accepted {f:?}"),
            }
        };
        assert!(err(p(), &[vec![0, 1]]).contains("at least 3"));
        assert!(err(p(), &[vec![0, 1, 1, 2]]).contains("more than once"));
        assert!(err(p(), &[vec![0, 1, 9]]).contains("out of range"));
        assert!(err(p()[..3].to_vec(), &[vec![0, 1, 2], vec![0, 1, 2]]).contains("directed edge"));
        // clockwise face
        assert!(err(p()[..3].to_vec(), &[vec![0, 2, 1]]).contains("clockwise"));
        // one CW + one CCW sharing an edge in the same direction
        assert!(err(p()[..4].to_vec(), &[vec![0, 1, 2], vec![0, 1, 3]]).contains("directed edge"));
        // three faces on one edge (0,1): two on one side are ... use abstract fan
        let q = vec![v(0., 0.), v(1., 0.), v(0.5, 1.), v(0.5, -1.), v(0.5, 2.)];
        assert!(err(q, &[vec![0, 1, 2], vec![1, 0, 3], vec![0, 1, 4]]).contains("more than two faces"));
        // bow-tie: two triangles touching at vertex 0
        let b = vec![v(0., 0.), v(1., 0.), v(1., 1.), v(-1., 0.), v(-1., -1.)];
        assert!(err(b, &[vec![0, 1, 2], vec![0, 3, 4]]).contains("non-manifold"));
        // unused vertex
        assert!(err(p(), &[vec![0, 1, 2]]).contains("not used"));
        // non-finite
        let mut n = p();
        n[1].x = f64::NAN;
        assert!(matches!(PolyMesh::from_polygons(n, &[vec![0, 1, 2]]), Err(Error::NonFinite { .. })));
        // bad offsets
        let fl = FaceList { offsets: vec![0, 5], indices: vec![0, 1, 2] };
        assert!(PolyMesh::from_faces(p(), &fl).is_err());
        let fl = FaceList { offsets: vec![0, 3, 1, 3], indices: vec![0, 1, 2] };
        assert!(PolyMesh::from_faces(p(), &fl).is_err());
        let fl = FaceList { offsets: vec![], indices: vec![] };
        assert!(PolyMesh::from_faces(p(), &fl).is_err());
        // An offset past the end before the last (which is the length): an error, not a panic.
        let fl = FaceList { offsets: vec![0, 10, 3], indices: vec![0, 1, 2] };
        assert!(PolyMesh::from_faces(p(), &fl).unwrap_err().to_string().contains("past the end"));
        // degenerate (collinear) triangle
        let c = vec![v(0., 0.), v(1., 0.), v(2., 0.)];
        assert!(err(c, &[vec![0, 1, 2]]).contains("degenerate"));
    }

    #[test]
    fn fuzz_small_random_faces_never_panic() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let pos: Vec<DVec2> = (0..6).map(|i| v((i % 3) as f64, (i / 3) as f64)).collect();
        let mut ok = 0;
        for _ in 0..3000 {
            let nf = rng.random_range(0..4);
            let faces: Vec<Vec<u32>> = (0..nf).map(|_| (0..rng.random_range(2..6)).map(|_| rng.random_range(0..7)).collect()).collect();
            if let Ok(m) = PolyMesh::from_polygons(pos.clone(), &faces) {
                m.validate().unwrap();
                ok += 1;
            }
        }
        assert!(ok < 3000);
    }
}
