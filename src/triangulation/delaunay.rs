//! The plain (unconstrained) Delaunay triangulation of a point set over its convex hull.
//!
//! The pipeline triangulates inside a shape ([`super::triangulate`]); this is the same engine
//! (spade's bulk load, exact predicates) on bare points, for cross-validation against CGAL's
//! `Delaunay_triangulation_2` (cpp_tests/) and for hosts that bring their own points.
//!
//! Co-circular ties (four or more points on one empty circle, e.g. integer grids) are broken by
//! spade's construction order, not by CGAL's symbolic perturbation: on such input the triangle
//! sets may differ while both are Delaunay; on generic input they are identical.

use super::Vx;
use crate::error::{Error, Result};
use crate::mesh::{PolyMesh, NONE};
use crate::progress::Progress;
use crate::shape::MAX_COORDINATE;
use glam::DVec2;
use rayon::prelude::*;
use spade::handles::{FixedFaceHandle, InnerTag};
use spade::{DelaunayTriangulation, Triangulation as _};

/// Most points [`delaunay`] accepts.
pub const MAX_DELAUNAY_POINTS: usize = super::MAX_POINTS;

/// The result of [`delaunay`].
#[derive(Debug, Clone)]
pub struct Delaunay {
    /// Triangles over the convex hull, counter-clockwise. Vertex k is the k-th distinct input
    /// point in input order (exact duplicates are merged into their first occurrence).
    pub mesh: PolyMesh,
    /// For each input point, its mesh vertex; `#N`.
    pub input_vertex: Vec<u32>,
}

/// Delaunay triangulation of `points` (mm, `#N`, finite, `|x|, |y| ≤ MAX_COORDINATE`).
///
/// Output: a [`Delaunay`] whose mesh covers the convex hull. Errors: `NonFinite` or `OutOfRange`
/// naming `points[i]`, `OutOfRange` for more than [`MAX_DELAUNAY_POINTS`], `InvalidArgument`
/// when fewer than 3 distinct points or all collinear (no triangle exists). Progress is
/// reported at the start and end only (the bulk load is one step).
///
/// The mesh is the one [`PolyMesh::from_faces`] would build from spade's triangles in spade's
/// face order, built in one pass from spade's adjacency without `from_faces`' checks: spade's
/// triangulation is a manifold by construction and its triangles are counter-clockwise by the
/// same exact orientation predicate the mesh's invariant uses (debug builds validate the mesh).
pub fn delaunay(points: &[DVec2], progress: &mut Progress) -> Result<Delaunay> {
    if points.len() > MAX_DELAUNAY_POINTS {
        return Err(Error::out_of_range("points.len()", points.len() as f64, 3.0, MAX_DELAUNAY_POINTS as f64));
    }
    for (i, p) in points.iter().enumerate() {
        for (c, v) in [("x", p.x), ("y", p.y)] {
            crate::error::check_finite(format_args!("points[{i}].{c}"), v)?;
            if v.abs() > MAX_COORDINATE || (v != 0.0 && v.abs() < spade::MIN_ALLOWED_VALUE) {
                return Err(Error::out_of_range(format!("points[{i}].{c}"), v, -MAX_COORDINATE, MAX_COORDINATE));
            }
        }
    }
    progress.report(0.0)?;
    // Merge exact duplicates (−0 and 0 are the same point) keeping the first occurrence.
    let key = |p: DVec2| ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits());
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    order.par_sort_unstable_by_key(|&i| (key(points[i as usize]), i));
    let mut first = vec![0u32; points.len()];
    for w in 0..order.len() {
        let i = order[w] as usize;
        first[i] = if w > 0 && key(points[order[w - 1] as usize]) == key(points[i]) { first[order[w - 1] as usize] } else { i as u32 };
    }
    drop(order);
    let mut input_vertex = vec![0u32; points.len()];
    let mut positions = Vec::with_capacity(points.len());
    for i in 0..points.len() {
        input_vertex[i] = if first[i] as usize == i {
            positions.push(points[i]);
            (positions.len() - 1) as u32
        } else {
            input_vertex[first[i] as usize]
        };
    }
    // In the order spade's bulk load sorts into, in parallel (its own sort then finds it done).
    let sites = super::presorted_vertices(&positions);
    let dt: DelaunayTriangulation<Vx> =
        DelaunayTriangulation::bulk_load(sites).map_err(|e| Error::invalid("points", format!("spade rejected the points: {e:?}")))?;
    // Triangle k is spade's k-th inner face; side j runs from vertex j to j + 1, as in spade's
    // `vertices()`. A bulk load deletes no face, so inner face k has index k + 1 (0 is the outer
    // face); the rank table is only a guard should that change.
    let faces: Vec<FixedFaceHandle<InnerTag>> = dt.fixed_inner_faces().collect();
    if faces.is_empty() {
        return Err(Error::invalid("points", format!("no triangle: {} distinct points, fewer than 3 or all collinear", positions.len())));
    }
    let rank: Option<Vec<u32>> = (!faces.par_iter().enumerate().all(|(k, f)| f.index() == k + 1)).then(|| {
        let mut rank = vec![NONE; dt.num_all_faces()];
        for (k, f) in faces.iter().enumerate() {
            rank[f.index()] = k as u32;
        }
        rank
    });
    let triangle_of = |index: usize| rank.as_ref().map_or(index as u32 - 1, |r| r[index]);
    let (tris, adj): (Vec<[u32; 3]>, Vec<[u32; 3]>) = faces
        .par_iter()
        .with_min_len(4096)
        .map(|&f| {
            let es = dt.face(f).adjacent_edges();
            (es.map(|e| e.from().data().id), es.map(|e| e.rev().face().as_inner().map_or(NONE, |g| triangle_of(g.fix().index()))))
        })
        .unzip();
    drop(dt);
    let mesh = PolyMesh::from_triangles_unchecked(positions, &tris, &adj);
    progress.report(1.0)?;
    Ok(Delaunay { mesh, input_vertex })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn incircle(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
        let p = |v: DVec2| robust::Coord { x: v.x, y: v.y };
        robust::incircle(p(a), p(b), p(c), p(d))
    }

    #[test]
    fn random_points_are_delaunay_and_keep_their_order() {
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts: Vec<DVec2> = (0..2000).map(|_| DVec2::new(next() * 100.0, next() * 100.0)).collect();
        pts.push(pts[17]);
        let d = delaunay(&pts, &mut Progress::none()).unwrap();
        d.mesh.validate().unwrap();
        assert_eq!(d.mesh.num_vertices(), 2000);
        assert_eq!(d.input_vertex[2000], 17);
        assert!((0..2000).all(|i| d.mesh.position(d.input_vertex[i]) == pts[i]));
        // Euler: T = 2N − 2 − H for a triangulated convex hull with H hull vertices.
        let hull = d.mesh.boundary_vertex_count();
        assert_eq!(d.mesh.num_faces(), 2 * 2000 - 2 - hull);
        // Empty circumcircles across every interior edge (exact predicate).
        for e in 0..d.mesh.num_edges() as u32 {
            let h = PolyMesh::edge_half_edge(e);
            let t = PolyMesh::twin(h);
            if d.mesh.face(h).is_none() || d.mesh.face(t).is_none() {
                continue;
            }
            let (a, b) = (d.mesh.position(d.mesh.origin(h)), d.mesh.position(d.mesh.dest(h)));
            let c = d.mesh.position(d.mesh.dest(d.mesh.next(h)));
            let opp = d.mesh.position(d.mesh.dest(d.mesh.next(t)));
            assert!(incircle(a, b, c, opp) <= 0.0, "edge {e} is not locally Delaunay");
        }
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        let collinear: Vec<DVec2> = (0..10).map(|i| DVec2::new(i as f64, 2.0 * i as f64)).collect();
        assert!(matches!(delaunay(&collinear, &mut Progress::none()), Err(Error::InvalidArgument { .. })));
        let two = [DVec2::ZERO, DVec2::ONE, DVec2::ONE];
        assert!(delaunay(&two, &mut Progress::none()).is_err());
        let nan = [DVec2::ZERO, DVec2::new(f64::NAN, 0.0), DVec2::ONE];
        assert!(matches!(delaunay(&nan, &mut Progress::none()), Err(Error::NonFinite { .. })));
    }
}
