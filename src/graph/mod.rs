//! Stage 6 — the pattern graph (docs/pipeline.md §6): the plane graph whose Euler tour becomes the
//! toolpath. This file holds the graph type shared with the tour stage; the builders
//! [`medial_graph`] and [`dual_graph`] (of a quad-dominant mesh) live beside it.
//!
//! The graph is embedded in the plane: every vertex has a position (mm), every edge is the
//! straight segment between its ends, and each vertex lists its incident edge ends in
//! counter-clockwise order (a rotation system). At a 4-valent vertex with rotation
//! `[r0, r1, r2, r3]` the *straight* (crossing) transition pairs (r0, r2)(r1, r3); the two
//! non-crossing smoothings pair (r0, r1)(r2, r3) and (r1, r2)(r3, r0).
//!
//! Convention for medial graphs: the rotation of a 4-valent vertex starts with the two ends
//! that lie in the same mesh face, so (r0, r1)(r2, r3) is the smoothing "along the faces" and
//! (r1, r2)(r3, r0) the one "around the mesh vertices".

mod dual;
mod medial;

pub use dual::{dual_graph, dual_graph_with, DualEdge, DualGraph, DualOptions, DualVertex};
pub use medial::{medial_graph, MedialGraph};

use crate::error::{check_finite_points, Error, Result};
use glam::DVec2;

/// One end of an edge: edge id and which end (0 = `edges[e][0]`, 1 = `edges[e][1]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EdgeEnd {
    pub edge: u32,
    pub end: u8,
}

/// A plane-embedded multigraph with a rotation system.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternGraph {
    /// Vertex positions, mm; `#V`.
    pub positions: Vec<DVec2>,
    /// Undirected edges as vertex pairs; `#E`. Self-loops are not allowed.
    pub edges: Vec<[u32; 2]>,
    /// CSR offsets into `rotation`, `#V + 1`.
    pub rotation_offsets: Vec<u32>,
    /// Incident edge ends of each vertex in counter-clockwise order; `2·#E` in all.
    pub rotation: Vec<EdgeEnd>,
}

impl PatternGraph {
    /// Builds a graph from positions and edges, computing the rotation system by sorting each
    /// vertex's incident edges by angle (counter-clockwise from +x). `O(E log E)`.
    pub fn from_edges(positions: Vec<DVec2>, edges: Vec<[u32; 2]>) -> Result<PatternGraph> {
        let n = positions.len();
        check_finite_points("positions", &positions)?;
        if edges.len() > (u32::MAX / 2) as usize || n > u32::MAX as usize {
            return Err(Error::out_of_range("edges.len()", edges.len() as f64, 0.0, (u32::MAX / 2) as f64));
        }
        let mut degree = vec![0u32; n + 1];
        for (e, &[a, b]) in edges.iter().enumerate() {
            if a as usize >= n || b as usize >= n {
                return Err(Error::invalid(format!("edges[{e}]"), format!("vertex index ({a}, {b}) out of range for {n} vertices")));
            }
            if a == b {
                return Err(Error::invalid(format!("edges[{e}]"), format!("self-loop at vertex {a}")));
            }
            if positions[a as usize] == positions[b as usize] {
                return Err(Error::invalid(format!("edges[{e}]"), format!("zero length: vertices {a} and {b} coincide")));
            }
            degree[a as usize + 1] += 1;
            degree[b as usize + 1] += 1;
        }
        for v in 0..n {
            degree[v + 1] += degree[v];
        }
        let offsets = degree;
        let mut fill = offsets[..n].to_vec();
        let mut rotation = vec![EdgeEnd { edge: 0, end: 0 }; 2 * edges.len()];
        for (e, &[a, b]) in edges.iter().enumerate() {
            for (end, v) in [(0u8, a), (1u8, b)] {
                rotation[fill[v as usize] as usize] = EdgeEnd { edge: e as u32, end };
                fill[v as usize] += 1;
            }
        }
        let mut g = PatternGraph { positions, edges, rotation_offsets: offsets, rotation };
        for v in 0..n {
            let (s, t) = (g.rotation_offsets[v] as usize, g.rotation_offsets[v + 1] as usize);
            let mut ends = g.rotation[s..t].to_vec();
            ends.sort_by(|x, y| g.end_angle(*x).total_cmp(&g.end_angle(*y)).then(x.cmp(y)));
            g.rotation[s..t].copy_from_slice(&ends);
        }
        Ok(g)
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }
    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
    /// Degree of vertex `v`.
    pub fn degree(&self, v: u32) -> usize {
        (self.rotation_offsets[v as usize + 1] - self.rotation_offsets[v as usize]) as usize
    }
    /// Incident edge ends of `v`, counter-clockwise.
    pub fn ends(&self, v: u32) -> &[EdgeEnd] {
        &self.rotation[self.rotation_offsets[v as usize] as usize..self.rotation_offsets[v as usize + 1] as usize]
    }
    /// The vertex at edge end `x`.
    pub fn vertex_at(&self, x: EdgeEnd) -> u32 {
        self.edges[x.edge as usize][x.end as usize]
    }
    /// The vertex at the other end of `x`'s edge.
    pub fn opposite_vertex(&self, x: EdgeEnd) -> u32 {
        self.edges[x.edge as usize][1 - x.end as usize]
    }
    /// Unit direction leaving the vertex at `x` along its edge.
    pub fn end_direction(&self, x: EdgeEnd) -> DVec2 {
        (self.positions[self.opposite_vertex(x) as usize] - self.positions[self.vertex_at(x) as usize]).normalize()
    }
    /// Angle (radians, in (−π, π]) of the edge leaving the vertex at `x`.
    pub fn end_angle(&self, x: EdgeEnd) -> f64 {
        let d = self.positions[self.opposite_vertex(x) as usize] - self.positions[self.vertex_at(x) as usize];
        let a = d.y.atan2(d.x);
        // atan2 gives −π for (−1, −0.0): fold it onto π so the range is (−π, π] as documented.
        if a == -std::f64::consts::PI {
            std::f64::consts::PI
        } else {
            a
        }
    }
    /// Turning angle in degrees (0 = straight on, 180 = reversal) of a path arriving at a vertex
    /// along end `arrive` and leaving along end `leave` (both ends at that vertex).
    pub fn turn_deg(&self, arrive: EdgeEnd, leave: EdgeEnd) -> f64 {
        let incoming = -self.end_direction(arrive);
        let outgoing = self.end_direction(leave);
        incoming.perp_dot(outgoing).atan2(incoming.dot(outgoing)).abs().to_degrees()
    }
    /// Histogram of vertex degrees: `hist[d]` vertices of degree d.
    pub fn degree_histogram(&self) -> Vec<usize> {
        let mut h = Vec::new();
        for v in 0..self.vertex_count() as u32 {
            let d = self.degree(v);
            if h.len() <= d {
                h.resize(d + 1, 0);
            }
            h[d] += 1;
        }
        h
    }
    /// Connected components (vertices of degree 0 are not counted).
    pub fn component_count(&self) -> usize {
        let roots = self.component_roots();
        (0..self.vertex_count() as u32).filter(|&v| self.degree(v) > 0 && roots[v as usize] == v).count()
    }

    /// For every vertex, the smallest vertex id of its connected component (union-find over the
    /// edges in edge order, which follows the mesh: good locality). `O(E α(V))`.
    pub(crate) fn component_roots(&self) -> Vec<u32> {
        let n = self.vertex_count();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        for &[a, b] in &self.edges {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                // The smaller root wins, so every root is its component's smallest id.
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
        for v in 0..n as u32 {
            parent[v as usize] = find(&mut parent, v);
        }
        parent
    }
    /// True when every vertex has even degree and the edges form one component.
    pub fn is_eulerian(&self) -> bool {
        (0..self.vertex_count() as u32).all(|v| self.degree(v) % 2 == 0) && self.component_count() <= 1
    }

    /// Checks the invariants: CSR shape, finite positions (`NonFinite` naming
    /// `graph.positions[i]`), edges between existing vertices at distinct positions (no loops,
    /// no zero length), every edge end listed exactly once
    /// at its vertex, counter-clockwise order (angles non-decreasing from some start).
    /// A violation is `InvalidArgument` on `graph` (graphs can be built by hand from the public fields).
    pub fn validate(&self) -> Result<()> {
        let n = self.vertex_count();
        if self.rotation_offsets.len() != n + 1
            || self.rotation_offsets[0] != 0
            || *self.rotation_offsets.last().unwrap() as usize != self.rotation.len()
        {
            return Err(Error::invalid("graph", "rotation offsets malformed"));
        }
        if self.rotation.len() != 2 * self.edges.len() {
            return Err(Error::invalid("graph", "rotation must list 2·#E ends"));
        }
        for v in 0..n {
            if self.rotation_offsets[v] > self.rotation_offsets[v + 1] {
                return Err(Error::invalid("graph", format!("offsets decrease at vertex {v}")));
            }
        }
        use rayon::prelude::*;
        check_finite_points("graph.positions", &self.positions)?;
        // Per vertex, in parallel (the first bad vertex in index order is reported). Every end
        // listed at its own vertex, none twice and 2·#E of them: then every end is listed, so
        // checking each end's far vertex here checks both ends of every edge.
        let bad = (0..n as u32).into_par_iter().with_min_len(1024).find_map_first(|v| {
            let ends = self.ends(v);
            for x in ends {
                if x.edge as usize >= self.edges.len() || x.end > 1 || self.vertex_at(*x) != v {
                    return Some(format!("vertex {v} lists a foreign end {x:?}"));
                }
                // Before the rotation check below looks up the far end. A loop or an edge of
                // zero length has no direction (the tours' turns would be NaN).
                let far = self.opposite_vertex(*x);
                if far as usize >= n {
                    return Some(format!("edge {} joins vertices ({v}, {far}), out of range for {n} vertices", x.edge));
                }
                if self.positions[far as usize] == self.positions[v as usize] {
                    return Some(format!(
                        "edge {} joins vertices ({v}, {far}) at the same position (a loop or an edge of zero length)",
                        x.edge
                    ));
                }
            }
            // Every end is listed at its own vertex only, so a repeat can only be within one
            // vertex's list.
            if let Some(x) = repeated_end(ends) {
                return Some(format!("end {x:?} listed twice"));
            }
            // CCW: the angular steps between consecutive ends add up to one full turn, i.e.
            // going round the ends once, the angle (in [0, 2π)) drops exactly once (none if
            // all ends point the same way). Compared exactly, without atan2.
            if ends.len() >= 2 {
                let at = self.positions[v as usize];
                let tip = |x: &EdgeEnd| self.positions[self.opposite_vertex(*x) as usize];
                let drops = (0..ends.len()).filter(|&i| angle_less(at, tip(&ends[(i + 1) % ends.len()]), tip(&ends[i]))).count();
                if drops > 1 {
                    return Some(format!("rotation at vertex {v} is not counter-clockwise"));
                }
            }
            None
        });
        match bad {
            Some(m) => Err(Error::invalid("graph", m)),
            None => Ok(()),
        }
    }
}

/// An end that appears twice in `ends` (the later copy), if any.
fn repeated_end(ends: &[EdgeEnd]) -> Option<EdgeEnd> {
    // Pairwise for the degrees patterns have; sorted beyond.
    if ends.len() <= 16 {
        return (1..ends.len()).find_map(|i| ends[..i].contains(&ends[i]).then_some(ends[i]));
    }
    let mut sorted = ends.to_vec();
    sorted.sort_unstable();
    sorted.windows(2).find_map(|w| (w[0] == w[1]).then_some(w[1]))
}

/// True when the direction from `at` to `a` has a smaller angle in [0, 2π) than the direction
/// from `at` to `b` (exact: the sign of each difference and an exact orientation predicate).
fn angle_less(at: DVec2, a: DVec2, b: DVec2) -> bool {
    // Upper half [0, π): y > 0, or y = 0 and x > 0; the lower half is [π, 2π).
    let lower = |p: DVec2| p.y < at.y || (p.y == at.y && p.x < at.x);
    match (lower(a), lower(b)) {
        (false, true) => true,
        (true, false) => false,
        _ => crate::shape::orient(at, a, b) > 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plus sign: centre 0 with arms to 1..4 and a square ring joining the arm tips.
    fn wheel() -> PatternGraph {
        let p = vec![DVec2::ZERO, DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y];
        PatternGraph::from_edges(p, vec![[0, 3], [1, 0], [0, 2], [4, 0], [1, 2], [2, 3], [3, 4], [4, 1]]).unwrap()
    }

    #[test]
    fn rotation_is_counter_clockwise_and_valid() {
        let g = wheel();
        g.validate().unwrap();
        let around: Vec<u32> = g.ends(0).iter().map(|&x| g.opposite_vertex(x)).collect();
        // Sorted by angle from −π: −y (4), +x (1), +y (2), −x (3).
        assert_eq!(around, vec![4, 1, 2, 3]);
        assert_eq!(g.degree_histogram(), vec![0, 0, 0, 4, 1]);
        assert!(!g.is_eulerian(), "rim vertices have degree 3");
        assert_eq!(g.component_count(), 1);
    }

    #[test]
    fn turns_in_degrees() {
        let g = wheel();
        let e = |edge: u32, v: u32| EdgeEnd { edge, end: if g.edges[edge as usize][0] == v { 0 } else { 1 } };
        // Arrive at 0 from 3 (heading +x), leave towards 1: straight.
        assert!(g.turn_deg(e(0, 0), e(1, 0)).abs() < 1e-12);
        assert!((g.turn_deg(e(0, 0), e(2, 0)) - 90.0).abs() < 1e-12);
        assert!((g.turn_deg(e(0, 0), e(0, 0)) - 180.0).abs() < 1e-12);
    }

    #[test]
    fn bad_graphs_are_rejected() {
        assert!(PatternGraph::from_edges(vec![DVec2::ZERO], vec![[0, 0]]).unwrap_err().to_string().contains("self-loop"));
        assert!(PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::X], vec![[0, 2]]).unwrap_err().to_string().contains("edges[0]"));
        assert!(PatternGraph::from_edges(vec![DVec2::ZERO, DVec2::ZERO], vec![[0, 1]]).unwrap_err().to_string().contains("zero length"));
        assert!(PatternGraph::from_edges(vec![DVec2::new(f64::NAN, 0.0)], vec![]).is_err());
        let mut g = wheel();
        g.rotation.swap(0, 1);
        assert!(g.validate().is_err());
    }

    /// Hand-built graphs (the fields are public) with a non-finite position or an edge to a
    /// vertex that does not exist are errors, not panics.
    #[test]
    fn non_finite_positions_and_foreign_vertices_are_errors() {
        let mut g = wheel();
        g.positions[3].y = f64::NAN;
        match g.validate() {
            Err(Error::NonFinite { argument, .. }) => assert_eq!(argument, "graph.positions[3]"),
            other => panic!("{other:?}"),
        }
        let mut g = wheel();
        g.edges[5][1] = 99;
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("edge 5") && e.contains("99"), "{e}");
        // A loop at the centre, and an edge whose ends were moved onto each other.
        let mut g = wheel();
        g.edges[0] = [0, 0];
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("edge 0") && e.contains("same position"), "{e}");
        let mut g = wheel();
        g.positions[1] = g.positions[2];
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("same position"), "{e}");
    }

    /// An end listed twice is an error, at any degree (pairwise below 17 ends, sorted above).
    #[test]
    fn repeated_ends_are_errors() {
        let mut g = wheel();
        let base = g.rotation_offsets[0] as usize;
        g.rotation[base + 2] = g.rotation[base];
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("listed twice"), "{e}");
        let star = |n: usize| {
            let mut p = vec![DVec2::ZERO];
            p.extend((0..n).map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / n as f64)));
            PatternGraph::from_edges(p, (1..=n as u32).map(|k| [0, k]).collect()).unwrap()
        };
        let mut big = star(20);
        big.validate().unwrap();
        let base = big.rotation_offsets[0] as usize;
        big.rotation[base + 19] = big.rotation[base + 3];
        let e = big.validate().unwrap_err().to_string();
        assert!(e.contains("listed twice"), "{e}");
        assert_eq!(repeated_end(&star(20).rotation[base..base + 20]), None);
    }

    /// The CCW check holds for every cyclic shift of a valid rotation (the start may sit on
    /// either side of the angle cut at +x) and fails for every transposition of two ends.
    #[test]
    fn counter_clockwise_check_is_cut_independent() {
        let g = wheel();
        let base = g.rotation_offsets[0] as usize;
        let d = g.degree(0);
        for shift in 0..d {
            let mut h = g.clone();
            h.rotation[base..base + d].rotate_left(shift);
            h.validate().unwrap_or_else(|e| panic!("shift {shift}: {e}"));
            for (i, j) in [(0, 1), (0, 2), (1, 3)] {
                let mut bad = h.clone();
                bad.rotation.swap(base + i, base + j);
                assert!(bad.validate().is_err(), "shift {shift}, swap {i} {j}");
            }
        }
        // Collinear ends at the cut (+x and the vertex's own y): exact, no tolerance needed.
        assert!(angle_less(DVec2::ZERO, DVec2::X, DVec2::Y));
        assert!(angle_less(DVec2::ZERO, DVec2::NEG_X, DVec2::new(0.0, -1.0)));
        assert!(!angle_less(DVec2::ZERO, DVec2::new(1.0, -1e-300), DVec2::X));
    }
}
