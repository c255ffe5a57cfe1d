//! The medial graph of a polygon mesh (docs/pipeline.md §6): a vertex at the midpoint of every mesh
//! edge; every face contributes the cycle through its edge midpoints.
//!
//! Shapes (all index-based):
//! - medial vertex `v` **is** mesh edge `v` (#V_medial = #E_mesh), at the edge midpoint (mm);
//! - medial edge `k` belongs to face `edge_face[k]` and cuts off the corner at mesh vertex
//!   `edge_corner[k]`: it joins the midpoints of mesh half-edge `edge_half_edge[k]` and of its
//!   `next` (end 0 at the first). #E_medial = Σ face degrees = number of non-boundary half-edges.
//!
//! Degrees: 4 at interior mesh edges, 2 at boundary edges, for any face sizes. So the graph is
//! Eulerian whenever the mesh is edge-connected (which a validated [`PolyMesh`] component is).
//!
//! Rotation (the convention of [`crate::graph`]): at interior edge `e` with half-edges
//! `h = 2e` (face f1) and `t = 2e + 1` (face f2) the CCW rotation is
//! `[toward next(h), toward prev(h), toward next(t), toward prev(t)]`: r0, r1 lie in f1 and
//! r2, r3 in f2, so (r0, r1)(r2, r3) is the smoothing "along the faces" and (r1, r2)(r3, r0)
//! the one "around the mesh vertices" (r1, r2 both cut corners at the origin of h). It is built
//! from the connectivity, and geometrically CCW when the faces are convex; [`medial_graph`]
//! checks this with [`PatternGraph::validate`] and refuses meshes where it fails.
//!
//! # Pattern scale
//! The straight transition (r0, r2)(r1, r3) continues across the mesh edge into the other face:
//! on a square grid of edge h the straight strands are the lines x ± y = const, i.e. at ±45° to
//! the quad edges, spaced h/√2 apart. To print strands along a field θ at bead spacing s, mesh
//! with the field **rotated by 45°** ([`crate::field::Rotated`] with 45°) and quad edge
//! **h = √2·s** ([`crate::dithering::MeshKind::QuadMedial`] samples n = 1/h²).

use super::{EdgeEnd, PatternGraph};
use crate::error::{Error, Result};
use crate::mesh::{PolyMesh, NONE};
use glam::DVec2;
use rayon::prelude::*;

/// Output of [`medial_graph`]. See the module docs for the index maps.
#[derive(Debug, Clone)]
pub struct MedialGraph {
    /// The graph; vertex `v` is at the midpoint of mesh edge `v`.
    pub graph: PatternGraph,
    /// #E_medial: the face each medial edge lies in.
    pub edge_face: Vec<u32>,
    /// #E_medial: the mesh vertex whose corner the medial edge cuts.
    pub edge_corner: Vec<u32>,
    /// #E_medial: the mesh half-edge at end 0 (end 1 is at its `next`).
    pub edge_half_edge: Vec<u32>,
    /// `degree_histogram[d]` = medial vertices of degree d (only 2 and 4 occur).
    pub degree_histogram: Vec<usize>,
    /// Connected components of the graph (1 for a connected mesh).
    pub components: usize,
}

impl MedialGraph {
    /// The mesh edge of medial vertex `v` (the identity; kept for readability).
    pub fn mesh_edge(&self, v: u32) -> u32 {
        v
    }
}

/// Builds the medial graph of `mesh` (see the module docs).
///
/// Inputs: a mesh with at least one face, every face convex enough that its edge midpoints
/// appear in CCW order (strictly convex faces always do). Output: [`MedialGraph`], Eulerian and
/// connected. Errors (`InvalidArgument` on `mesh`): no faces, an invalid mesh, a rotation that is
/// not geometrically CCW (a non-convex face), coincident midpoints, or a disconnected mesh (the
/// graph would not be Eulerian; the error names the component count).
pub fn medial_graph(mesh: &PolyMesh) -> Result<MedialGraph> {
    if mesh.num_faces() == 0 {
        return Err(Error::invalid("mesh", "the mesh has no faces"));
    }
    // A PolyMesh is valid by construction (its constructors check, its edits keep it valid);
    // debug builds check again.
    #[cfg(debug_assertions)]
    mesh.validate().map_err(|e| Error::invalid("mesh", e.to_string()))?;
    let ne = mesh.num_edges();
    let positions: Vec<DVec2> = (0..ne as u32)
        .into_par_iter()
        .with_min_len(4096)
        .map(|e| {
            let (a, b) = mesh.edge_vertices(e);
            0.5 * (mesh.position(a) + mesh.position(b))
        })
        .collect();
    // One medial edge per face corner, in face order (faces in parallel, kept in order).
    let corners: Vec<(u32, u32)> = (0..mesh.num_faces() as u32)
        .into_par_iter()
        .with_min_len(1024)
        .flat_map_iter(|f| mesh.face_half_edges(f).map(move |h| (f, h)))
        .collect();
    if let Some(&(_, h)) = corners.par_iter().find_first(|&&(_, h)| positions[(h >> 1) as usize] == positions[(mesh.next(h) >> 1) as usize])
    {
        return Err(Error::invalid("mesh", format!("midpoints of edges {} and {} coincide", h >> 1, mesh.next(h) >> 1)));
    }
    let nh = mesh.num_half_edges();
    let mut he_medial = vec![NONE; nh];
    for (k, &(_, h)) in corners.iter().enumerate() {
        he_medial[h as usize] = k as u32;
    }
    let edges: Vec<[u32; 2]> = corners.par_iter().with_min_len(4096).map(|&(_, h)| [h >> 1, mesh.next(h) >> 1]).collect();
    let edge_face: Vec<u32> = corners.iter().map(|c| c.0).collect();
    let edge_corner: Vec<u32> = corners.par_iter().with_min_len(4096).map(|&(_, h)| mesh.dest(h)).collect();
    let edge_half_edge: Vec<u32> = corners.iter().map(|c| c.1).collect();
    let mut rotation_offsets = Vec::with_capacity(ne + 1);
    rotation_offsets.push(0u32);
    for e in 0..ne as u32 {
        let ends = [2 * e, 2 * e + 1].iter().filter(|&&h| !mesh.is_boundary_half_edge(h)).count() as u32;
        rotation_offsets.push(rotation_offsets[e as usize] + 2 * ends);
    }
    let rotation: Vec<EdgeEnd> = (0..ne as u32)
        .into_par_iter()
        .with_min_len(4096)
        .flat_map_iter(|e| {
            [2 * e, 2 * e + 1]
                .into_iter()
                .filter(|&h| !mesh.is_boundary_half_edge(h))
                .flat_map(|h| [EdgeEnd { edge: he_medial[h as usize], end: 0 }, EdgeEnd { edge: he_medial[mesh.prev(h) as usize], end: 1 }])
        })
        .collect();
    let graph = PatternGraph { positions, edges, rotation_offsets, rotation };
    graph.validate().map_err(|e| {
        Error::invalid("mesh", format!("the medial rotation built from the faces is not counter-clockwise (a non-convex face?): {e}"))
    })?;
    let degree_histogram = graph.degree_histogram();
    let components = graph.component_count();
    if components != 1 {
        return Err(Error::invalid(
            "mesh",
            format!("the mesh has {components} edge-connected components; the medial graph is not Eulerian"),
        ));
    }
    Ok(MedialGraph { graph, edge_face, edge_corner, edge_half_edge, degree_histogram, components })
}
