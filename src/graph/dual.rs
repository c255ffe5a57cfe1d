//! The dual graph of a polygon mesh made Eulerian (docs/pipeline.md §6): face centroids joined
//! across interior edges, plus boundary paths pairing odd faces, plus (if needed) duplicated
//! dual edges.
//!
//! In a quad mesh an interior face has dual degree 4 but a face with b boundary edges has
//! degree 4 − b, and a triangle 3 − b: odd faces have to be paired. [`dual_graph_with`] does it
//! in two steps.
//!
//! 1. **Boundary pairing.** Each boundary loop is walked (mesh on the left) as a cyclic sequence
//!    of *runs*: maximal stretches of consecutive boundary edges of one face. Each odd face is
//!    assigned to its first run (loops in [`PolyMesh`] half-edge order). The assigned odd runs
//!    `o_0, …, o_{k−1}` of a loop are joined in consecutive pairs, either (o_0, o_1)(o_2, o_3)…
//!    or (o_1, o_2)…(o_{k−1}, o_0), whichever has the shorter total path length (ties: the
//!    first). The path of a pair (a, b) follows the boundary forward from a to b:
//!    centroid(a) → midpoint of a's last boundary edge → boundary vertex → midpoint of the next
//!    boundary edge → … → midpoint of b's first boundary edge → centroid(b). Its inner
//!    vertices are new degree-2 vertices ([`DualVertex::BoundaryMidpoint`],
//!    [`DualVertex::BoundaryVertex`]) lying **on** the boundary; the arcs of different pairs are
//!    disjoint. a and b gain one degree each: a boundary quad ends with degree 4, a corner quad
//!    (two boundary edges, degree 2) is never odd and stays at 2.
//! 2. **Duplication** (a T-join, Chinese-postman style; only with
//!    [`DualOptions::duplicate_edges`], default on). Odd faces left over — interior triangles,
//!    or the last odd run of a loop with an odd count — are paired greedily in face order, each
//!    with the nearest unpaired odd face by breadth-first search over interior edges, and every
//!    dual edge on that path is doubled ([`DualEdge::Duplicate`]: a second, geometrically
//!    identical edge; the tour deposits material there twice). Not a minimum T-join.
//!    Without duplication, leftover odd faces are an error naming how many there are and why.
//!
//! The dual of a triangle mesh needs duplication almost everywhere; use the medial graph for
//! meshes with many triangles. Vertices: faces first (`v = f` for `f < #F`), then the boundary
//! vertices that paths use. The rotation is geometric ([`PatternGraph::from_edges`]).

use super::PatternGraph;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use glam::DVec2;
use std::collections::{HashMap, VecDeque};

/// What a dual-graph vertex stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DualVertex {
    /// The centroid of mesh face `f`.
    Face(u32),
    /// The midpoint of boundary mesh edge `e` (on a boundary path).
    BoundaryMidpoint(u32),
    /// Boundary mesh vertex `v` (on a boundary path).
    BoundaryVertex(u32),
}

/// What a dual-graph edge stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DualEdge {
    /// Crosses interior mesh edge `e`, joining its two faces.
    Interior(u32),
    /// A piece of a boundary pairing path along boundary loop `loop_index`.
    Boundary { loop_index: u32 },
    /// A second copy of the dual edge across interior mesh edge `e` (parity fix).
    Duplicate(u32),
}

/// Options of [`dual_graph_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DualOptions {
    /// Fix odd faces left after boundary pairing by duplicating dual edges (default true).
    pub duplicate_edges: bool,
}

impl Default for DualOptions {
    fn default() -> Self {
        DualOptions { duplicate_edges: true }
    }
}

impl DualOptions {
    /// Sets [`DualOptions::duplicate_edges`].
    pub fn with_duplicate_edges(mut self, on: bool) -> Self {
        self.duplicate_edges = on;
        self
    }
}

/// Output of [`dual_graph`].
#[derive(Debug, Clone)]
pub struct DualGraph {
    pub graph: PatternGraph,
    /// #V: what each vertex is.
    pub vertex_kind: Vec<DualVertex>,
    /// #E: what each edge is.
    pub edge_kind: Vec<DualEdge>,
    /// Faces of odd dual degree before any fix.
    pub odd_faces: usize,
    /// Pairs joined by boundary paths.
    pub boundary_pairs: usize,
    /// Dual edges doubled by step 2.
    pub duplicated_edges: usize,
    /// `degree_histogram[d]` = vertices of degree d.
    pub degree_histogram: Vec<usize>,
    /// Connected components (1).
    pub components: usize,
}

/// [`dual_graph_with`] with default options (duplication allowed).
pub fn dual_graph(mesh: &PolyMesh) -> Result<DualGraph> {
    dual_graph_with(mesh, &DualOptions::default())
}

/// Builds the Eulerian dual graph of `mesh` (see the module docs).
///
/// Inputs: a mesh with at least one face. Output: a connected [`DualGraph`] with all degrees
/// even. Errors (`InvalidArgument` on `mesh`): no faces, an invalid mesh, a disconnected mesh,
/// odd faces left when duplication is off (the message counts them), coincident vertices.
pub fn dual_graph_with(mesh: &PolyMesh, options: &DualOptions) -> Result<DualGraph> {
    if mesh.num_faces() == 0 {
        return Err(Error::invalid("mesh", "the mesh has no faces"));
    }
    mesh.validate().map_err(|e| Error::invalid("mesh", e.to_string()))?;
    let nf = mesh.num_faces();
    let mut positions: Vec<DVec2> = (0..nf as u32).map(|f| mesh.face_centroid(f)).collect();
    let mut vertex_kind: Vec<DualVertex> = (0..nf as u32).map(DualVertex::Face).collect();
    let mut edges: Vec<[u32; 2]> = Vec::new();
    let mut edge_kind = Vec::new();
    let mut degree = vec![0u32; nf];
    for e in 0..mesh.num_edges() as u32 {
        if let (f1, Some(f2)) = mesh.edge_faces(e) {
            edges.push([f1, f2]);
            edge_kind.push(DualEdge::Interior(e));
            degree[f1 as usize] += 1;
            degree[f2 as usize] += 1;
        }
    }
    let odd_faces = degree.iter().filter(|&&d| d % 2 == 1).count();

    // 1. Boundary pairing along every loop.
    let mut odd: Vec<bool> = degree.iter().map(|&d| d % 2 == 1).collect();
    let mut assigned = vec![false; nf];
    let mut seen = vec![false; mesh.num_half_edges()];
    let mut boundary_pairs = 0;
    let mut loop_index = 0u32;
    let mut vertex_of: HashMap<(u8, u32), u32> = HashMap::new();
    for g0 in (1..mesh.num_half_edges() as u32).step_by(2) {
        if seen[g0 as usize] || !mesh.is_boundary_half_edge(g0) {
            continue;
        }
        let mut lp = Vec::new();
        let mut g = g0;
        loop {
            seen[g as usize] = true;
            lp.push(g);
            g = mesh.next(g);
            if g == g0 {
                break;
            }
        }
        let face_of = |g: u32| mesh.face(g ^ 1).expect("boundary edge has a face");
        // Start at a face change so runs do not wrap around.
        let n = lp.len();
        if let Some(s) = (0..n).find(|&i| face_of(lp[i]) != face_of(lp[(i + n - 1) % n])) {
            lp.rotate_left(s);
        }
        // Runs: (face, first index, last index).
        let mut runs: Vec<(u32, usize, usize)> = Vec::new();
        for (i, &g) in lp.iter().enumerate() {
            let f = face_of(g);
            match runs.last_mut() {
                Some(r) if r.0 == f => r.2 = i,
                _ => runs.push((f, i, i)),
            }
        }
        let odd_runs: Vec<usize> = (0..runs.len())
            .filter(|&r| {
                let f = runs[r].0 as usize;
                if odd[f] && !assigned[f] {
                    assigned[f] = true;
                    true
                } else {
                    false
                }
            })
            .collect();
        let k = odd_runs.len();
        if k >= 2 {
            // Path from run a to run b: half-edge indices last(a) ..= first(b), cyclically.
            let arc = |a: usize, b: usize| -> Vec<u32> {
                let (from, to) = (runs[a].2, runs[b].1);
                let len = (to + n - from) % n + 1;
                (0..len).map(|i| lp[(from + i) % n]).collect()
            };
            let path_len = |a: usize, b: usize| -> f64 {
                let hs = arc(a, b);
                let mid = |g: u32| {
                    let (p, q) = mesh.edge_vertices(g >> 1);
                    0.5 * (mesh.position(p) + mesh.position(q))
                };
                let mut l =
                    positions[runs[a].0 as usize].distance(mid(hs[0])) + positions[runs[b].0 as usize].distance(mid(hs[hs.len() - 1]));
                for w in hs.windows(2) {
                    l += mid(w[0]).distance(mid(w[1]));
                }
                l
            };
            let pairs_for = |o: usize| -> Vec<(usize, usize)> {
                (0..k / 2).map(|i| (odd_runs[(o + 2 * i) % k], odd_runs[(o + 2 * i + 1) % k])).collect()
            };
            let total = |ps: &[(usize, usize)]| ps.iter().map(|&(a, b)| path_len(a, b)).sum::<f64>();
            let (p0, p1) = (pairs_for(0), pairs_for(1));
            let chosen = if total(&p1) < total(&p0) { p1 } else { p0 };
            for (a, b) in chosen {
                let hs = arc(a, b);
                let mut prev = runs[a].0;
                let mut push_vertex = |key: (u8, u32), p: DVec2, kind: DualVertex, positions: &mut Vec<DVec2>| -> u32 {
                    *vertex_of.entry(key).or_insert_with(|| {
                        positions.push(p);
                        vertex_kind.push(kind);
                        (positions.len() - 1) as u32
                    })
                };
                for (i, &g) in hs.iter().enumerate() {
                    let e = g >> 1;
                    let (p, q) = mesh.edge_vertices(e);
                    let m =
                        push_vertex((0, e), 0.5 * (mesh.position(p) + mesh.position(q)), DualVertex::BoundaryMidpoint(e), &mut positions);
                    edges.push([prev, m]);
                    edge_kind.push(DualEdge::Boundary { loop_index });
                    prev = m;
                    if i + 1 < hs.len() {
                        let v = mesh.dest(g);
                        let bv = push_vertex((1, v), mesh.position(v), DualVertex::BoundaryVertex(v), &mut positions);
                        edges.push([prev, bv]);
                        edge_kind.push(DualEdge::Boundary { loop_index });
                        prev = bv;
                    }
                }
                edges.push([prev, runs[b].0]);
                edge_kind.push(DualEdge::Boundary { loop_index });
                odd[runs[a].0 as usize] = false;
                odd[runs[b].0 as usize] = false;
                boundary_pairs += 1;
            }
        }
        loop_index += 1;
    }

    // 2. Duplication for what is left.
    let left: Vec<u32> = (0..nf as u32).filter(|&f| odd[f as usize]).collect();
    let mut duplicated_edges = 0;
    if !left.is_empty() {
        if !options.duplicate_edges {
            return Err(Error::invalid(
                "mesh",
                format!(
                    "{} of {odd_faces} odd-degree faces cannot be paired along the boundary ({} interior, the rest on loops with an \
                     odd count); the dual graph is not Eulerian without duplicated edges",
                    left.len(),
                    left.iter().filter(|&&f| !assigned[f as usize]).count()
                ),
            ));
        }
        // BFS with a touched list; parent edge per face.
        let mut parent = vec![u32::MAX; nf];
        let mut visited = vec![false; nf];
        let mut touched = Vec::new();
        let mut queue = VecDeque::new();
        for &s in &left {
            if !odd[s as usize] {
                continue;
            }
            visited[s as usize] = true;
            touched.push(s);
            queue.push_back(s);
            let mut found = None;
            'bfs: while let Some(f) = queue.pop_front() {
                for h in mesh.face_half_edges(f) {
                    let Some(g) = mesh.face(h ^ 1) else { continue };
                    if visited[g as usize] {
                        continue;
                    }
                    visited[g as usize] = true;
                    touched.push(g);
                    parent[g as usize] = h;
                    if odd[g as usize] {
                        found = Some(g);
                        break 'bfs;
                    }
                    queue.push_back(g);
                }
            }
            let Some(t) = found else {
                return Err(Error::Internal(format!("dual graph: odd face {s} has no odd partner in its component")));
            };
            let mut f = t;
            while f != s {
                let h = parent[f as usize];
                let g = mesh.face(h).expect("tree half-edge has a face");
                edges.push([g, f]);
                edge_kind.push(DualEdge::Duplicate(h >> 1));
                duplicated_edges += 1;
                f = g;
            }
            odd[s as usize] = false;
            odd[t as usize] = false;
            for &x in &touched {
                visited[x as usize] = false;
                parent[x as usize] = u32::MAX;
            }
            touched.clear();
            queue.clear();
        }
    }

    let graph = PatternGraph::from_edges(positions, edges).map_err(|e| Error::invalid("mesh", format!("dual graph: {e}")))?;
    let degree_histogram = graph.degree_histogram();
    let components = graph.component_count();
    if let Some(v) = (0..graph.vertex_count() as u32).find(|&v| graph.degree(v) % 2 == 1) {
        return Err(Error::Internal(format!("dual graph: vertex {v} has odd degree {} after pairing", graph.degree(v))));
    }
    if components != 1 {
        return Err(Error::invalid("mesh", format!("the mesh has {components} edge-connected components; the dual graph is not Eulerian")));
    }
    Ok(DualGraph { graph, vertex_kind, edge_kind, odd_faces, boundary_pairs, duplicated_edges, degree_histogram, components })
}
