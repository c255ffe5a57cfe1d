//! Mesh connectivity as plain arrays, the edges and boundary derived from it, and the
//! singularity index of a per-vertex cross field.

use super::reduce_cross_angle;
use crate::error::{check_finite, Error, Result};
use glam::DVec2;
use std::f64::consts::FRAC_PI_2;

/// A borrowed polygon mesh in CSR form (faces of mixed degree).
///
/// - `positions`: #V vertex positions, mm.
/// - `face_offsets`: #F + 1 non-decreasing offsets into `face_vertices`, first 0, last
///   `face_vertices.len()`; face f is `face_vertices[face_offsets[f]..face_offsets[f + 1]]`.
/// - `face_vertices`: vertex indices, each face counter-clockwise (signed area ≥ 0), ≥ 3
///   vertices, no vertex twice in a face.
///
/// Every undirected edge must be used by one face (boundary) or by two faces in opposite
/// directions (interior); vertices used by no face are allowed and simply isolated.
#[derive(Debug, Clone, Copy)]
pub struct FaceMesh<'a> {
    pub positions: &'a [DVec2],
    pub face_offsets: &'a [u32],
    pub face_vertices: &'a [u32],
}

impl<'a> FaceMesh<'a> {
    /// Wraps the three arrays (no checks; see [`FaceMesh::validate`]).
    pub fn new(positions: &'a [DVec2], face_offsets: &'a [u32], face_vertices: &'a [u32]) -> Self {
        FaceMesh { positions, face_offsets, face_vertices }
    }
    /// #V.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }
    /// #F (0 for malformed offsets).
    pub fn face_count(&self) -> usize {
        self.face_offsets.len().saturating_sub(1)
    }
    /// Vertices of face `f` (call after `validate`; panics on a bad `f`).
    pub fn face(&self, f: usize) -> &'a [u32] {
        &self.face_vertices[self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize]
    }
    /// Vertex-average centroid of face `f`, mm.
    pub fn face_centroid(&self, f: usize) -> DVec2 {
        let vs = self.face(f);
        vs.iter().map(|&v| self.positions[v as usize]).sum::<DVec2>() / vs.len() as f64
    }

    /// Checks every precondition listed on the type except edge manifoldness (see
    /// [`MeshTopology::build`]); errors name the array and index.
    pub fn validate(&self) -> Result<()> {
        let n = self.positions.len();
        if n > u32::MAX as usize {
            return Err(Error::out_of_range("positions.len()", n as f64, 0.0, u32::MAX as f64));
        }
        for (i, p) in self.positions.iter().enumerate() {
            if !p.x.is_finite() {
                return Err(Error::NonFinite { argument: format!("positions[{i}].x"), value: p.x });
            }
            if !p.y.is_finite() {
                return Err(Error::NonFinite { argument: format!("positions[{i}].y"), value: p.y });
            }
        }
        let offs = self.face_offsets;
        if offs.is_empty() || offs[0] != 0 {
            return Err(Error::invalid("face_offsets", "must start with 0 and have #F + 1 entries"));
        }
        if *offs.last().unwrap() as usize != self.face_vertices.len() {
            return Err(Error::invalid(
                "face_offsets",
                format!("last offset {} must equal face_vertices.len() = {}", offs.last().unwrap(), self.face_vertices.len()),
            ));
        }
        for f in 0..offs.len() - 1 {
            if offs[f + 1] < offs[f] || offs[f + 1] - offs[f] < 3 {
                return Err(Error::invalid(format!("face_offsets[{}]", f + 1), format!("face {f} has fewer than 3 vertices")));
            }
        }
        for (f, &start) in offs[..offs.len() - 1].iter().enumerate() {
            let vs = self.face(f);
            for (k, &v) in vs.iter().enumerate() {
                if v as usize >= n {
                    return Err(Error::invalid(
                        format!("face_vertices[{}]", start as usize + k),
                        format!("vertex index {v} of face {f} is out of range for {n} vertices"),
                    ));
                }
                // Quadratic scan for ordinary faces; sorted check below for huge ones.
                if vs.len() <= 64 && vs[..k].contains(&v) {
                    return Err(Error::invalid(
                        format!("face_vertices[{}]", start as usize + k),
                        format!("face {f} uses vertex {v} twice"),
                    ));
                }
            }
            if vs.len() > 64 {
                let mut sorted = vs.to_vec();
                sorted.sort_unstable();
                if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                    return Err(Error::invalid(format!("face {f}"), format!("uses vertex {} twice", w[0])));
                }
            }
            let o = self.positions[vs[0] as usize];
            let m = vs.len();
            let area2: f64 =
                (0..m).map(|k| (self.positions[vs[k] as usize] - o).perp_dot(self.positions[vs[(k + 1) % m] as usize] - o)).sum();
            if area2 < 0.0 {
                return Err(Error::invalid(
                    format!("face {f}"),
                    format!("is clockwise (signed area {} mm²); faces must be counter-clockwise", 0.5 * area2),
                ));
            }
        }
        Ok(())
    }
}

/// Edges and boundary of a [`FaceMesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeshTopology {
    /// Undirected edges (a < b), sorted; #E.
    pub edges: Vec<[u32; 2]>,
    /// Per edge: used by one face only; #E.
    pub edge_is_boundary: Vec<bool>,
    /// Per vertex: on a boundary edge; #V.
    pub vertex_is_boundary: Vec<bool>,
    /// Per vertex: the boundary cross direction (radians, in (−π/4, π/4]) for boundary
    /// vertices, `None` inside. It is arg(Σ ℓ_e e^{4iφ_e})/4 over the incident boundary edges
    /// (length ℓ, angle φ), so at a 90° corner both sides agree; where the sum cancels (a 45°
    /// or 135° corner) the longest incident boundary edge decides.
    pub boundary_tangent_rad: Vec<Option<f64>>,
}

impl MeshTopology {
    /// Validates `mesh` and derives its edges and boundary. `O(H log H)` for H half-edges.
    /// Errors on an edge used by more than two faces or twice in the same direction
    /// (non-manifold or inconsistently oriented faces).
    pub fn build(mesh: FaceMesh<'_>) -> Result<MeshTopology> {
        mesh.validate()?;
        let n = mesh.vertex_count();
        // (min, max, forward?, face)
        let mut half: Vec<(u32, u32, bool, u32)> = Vec::with_capacity(mesh.face_vertices.len());
        for f in 0..mesh.face_count() {
            let vs = mesh.face(f);
            for k in 0..vs.len() {
                let (a, b) = (vs[k], vs[(k + 1) % vs.len()]);
                half.push((a.min(b), a.max(b), a < b, f as u32));
            }
        }
        {
            use rayon::slice::ParallelSliceMut;
            half.par_sort_unstable();
        }
        let mut edges = Vec::with_capacity(half.len() / 2 + 1);
        let mut edge_is_boundary = Vec::with_capacity(half.len() / 2 + 1);
        let mut i = 0;
        while i < half.len() {
            let mut j = i + 1;
            while j < half.len() && half[j].0 == half[i].0 && half[j].1 == half[i].1 {
                j += 1;
            }
            let (a, b) = (half[i].0, half[i].1);
            match j - i {
                1 => {}
                2 if half[i].2 != half[i + 1].2 => {}
                2 => {
                    return Err(Error::invalid(
                        format!("face {}", half[i + 1].3),
                        format!(
                            "uses edge ({a}, {b}) in the same direction as face {}; faces must be consistently counter-clockwise",
                            half[i].3
                        ),
                    ))
                }
                k => {
                    return Err(Error::invalid(
                        format!("face {}", half[i + 2].3),
                        format!("edge ({a}, {b}) is shared by {k} faces (non-manifold)"),
                    ))
                }
            }
            edges.push([a, b]);
            edge_is_boundary.push(j - i == 1);
            i = j;
        }
        let mut vertex_is_boundary = vec![false; n];
        let mut sum = vec![DVec2::ZERO; n];
        let mut longest = vec![(0.0f64, 0.0f64); n];
        for (e, &[a, b]) in edges.iter().enumerate() {
            if !edge_is_boundary[e] {
                continue;
            }
            let d = mesh.positions[b as usize] - mesh.positions[a as usize];
            let (len, phi) = (d.length(), d.y.atan2(d.x));
            for v in [a as usize, b as usize] {
                vertex_is_boundary[v] = true;
                sum[v] += len * super::cross_to_complex(phi);
                if len > longest[v].0 {
                    longest[v] = (len, phi);
                }
            }
        }
        let boundary_tangent_rad = (0..n)
            .map(|v| {
                if !vertex_is_boundary[v] {
                    None
                } else if sum[v].length() > 1e-9 * longest[v].0 {
                    Some(super::complex_to_cross(sum[v]))
                } else {
                    Some(reduce_cross_angle(longest[v].1))
                }
            })
            .collect();
        Ok(MeshTopology { edges, edge_is_boundary, vertex_is_boundary, boundary_tangent_rad })
    }
}

/// A face around which the cross field turns: index = `index_quarters` / 4 (±1/4, ±1/2, …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singularity {
    /// Face id.
    pub face: u32,
    /// Index in quarter turns: +1 = index +1/4.
    pub index_quarters: i32,
    /// Face centroid (vertex average), mm.
    pub position: DVec2,
}

impl Singularity {
    /// The index as a number: `index_quarters / 4`.
    pub fn index(&self) -> f64 {
        self.index_quarters as f64 / 4.0
    }
}

/// Index of face `f` of a per-vertex cross field, in quarter turns: the sum over its
/// counter-clockwise edges (i → j) of the smallest cross rotation θ_j − θ_i reduced into
/// (−π/4, π/4], divided by π/2. The sum over all faces of a mesh equals the boundary's turning
/// in quarter turns (Poincaré–Hopf). Inputs: `mesh` (only face `f` is checked here),
/// `angles_rad` #V. Errors on a bad `f`, an out-of-range vertex index or a non-finite angle.
pub fn face_index_quarters(mesh: FaceMesh<'_>, angles_rad: &[f64], f: usize) -> Result<i32> {
    if f >= mesh.face_count() {
        return Err(Error::out_of_range("f", f as f64, 0.0, mesh.face_count() as f64 - 1.0));
    }
    let (a, b) = (mesh.face_offsets[f] as usize, mesh.face_offsets[f + 1] as usize);
    let vs = mesh.face_vertices.get(a..b).filter(|vs| vs.len() >= 3).ok_or_else(|| {
        Error::invalid(format!("face_offsets[{f}]"), format!("face {f} spans [{a}, {b}), not >= 3 entries of face_vertices"))
    })?;
    let mut angles = Vec::with_capacity(vs.len());
    for &v in vs {
        let t = *angles_rad
            .get(v as usize)
            .ok_or_else(|| Error::invalid("angles_rad", format!("has {} values; face {f} uses vertex {v}", angles_rad.len())))?;
        angles.push(check_finite(format_args!("angles_rad[{v}]"), t)?);
    }
    Ok(index_quarters_of(&angles))
}

/// Quarter-turn index of a closed loop of cross angles.
fn index_quarters_of(angles: &[f64]) -> i32 {
    let m = angles.len();
    let total: f64 = (0..m).map(|k| reduce_cross_angle(angles[(k + 1) % m] - angles[k])).sum();
    (total / FRAC_PI_2).round() as i32
}

/// All faces with a non-zero index. Inputs: a valid `mesh`; `angles_rad` #V finite per-vertex
/// cross angles (radians).
pub fn singularities(mesh: FaceMesh<'_>, angles_rad: &[f64]) -> Result<Vec<Singularity>> {
    mesh.validate()?;
    if angles_rad.len() != mesh.vertex_count() {
        return Err(Error::invalid(
            "angles_rad",
            format!("has {} values but the mesh has {} vertices", angles_rad.len(), mesh.vertex_count()),
        ));
    }
    if let Some(i) = angles_rad.iter().position(|a| !a.is_finite()) {
        return Err(Error::NonFinite { argument: format!("angles_rad[{i}]"), value: angles_rad[i] });
    }
    use rayon::prelude::*;
    Ok((0..mesh.face_count())
        .into_par_iter()
        .with_min_len(1024)
        .filter_map(|f| {
            let vs = mesh.face(f);
            let q = if vs.len() <= 8 {
                let mut a = [0.0f64; 8];
                for (k, &v) in vs.iter().enumerate() {
                    a[k] = angles_rad[v as usize];
                }
                index_quarters_of(&a[..vs.len()])
            } else {
                index_quarters_of(&vs.iter().map(|&v| angles_rad[v as usize]).collect::<Vec<_>>())
            };
            (q != 0).then(|| Singularity { face: f as u32, index_quarters: q, position: mesh.face_centroid(f) })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<DVec2>, Vec<u32>, Vec<u32>) {
        // Two CCW triangles of the unit square.
        (vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y], vec![0, 3, 6], vec![0, 1, 2, 0, 2, 3])
    }

    #[test]
    fn edges_and_boundary_of_two_triangles() {
        let (p, o, f) = square();
        let t = MeshTopology::build(FaceMesh::new(&p, &o, &f)).unwrap();
        assert_eq!(t.edges, vec![[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]]);
        assert_eq!(t.edge_is_boundary, vec![true, false, true, true, true]);
        assert!(t.vertex_is_boundary.iter().all(|&b| b));
        for a in &t.boundary_tangent_rad {
            assert!(a.unwrap().abs() < 1e-12, "square corners are aligned with the axes: {a:?}");
        }
    }

    #[test]
    fn rejects_bad_meshes() {
        let (p, o, f) = square();
        let bad_index = [0u32, 1, 9, 0, 2, 3];
        let e = MeshTopology::build(FaceMesh::new(&p, &o, &bad_index)).unwrap_err();
        assert!(e.to_string().contains("face_vertices[2]"), "{e}");
        let cw = [0u32, 2, 1, 0, 2, 3];
        assert!(MeshTopology::build(FaceMesh::new(&p, &o, &cw)).is_err());
        let same_dir = [vec![0u32, 1, 2], vec![0, 1, 2]].concat();
        assert!(MeshTopology::build(FaceMesh::new(&p, &o, &same_dir)).is_err());
        assert!(MeshTopology::build(FaceMesh::new(&p, &[0, 3], &f)).is_err());
        assert!(MeshTopology::build(FaceMesh::new(&p, &[], &f)).is_err());
        assert!(MeshTopology::build(FaceMesh::new(&p, &[0, 2, 6], &f)).is_err());
        let mut nan = p.clone();
        nan[2].y = f64::NAN;
        let e = MeshTopology::build(FaceMesh::new(&nan, &o, &f)).unwrap_err();
        assert!(e.to_string().contains("positions[2].y"), "{e}");
        let three = [0u32, 1, 2, 0, 2, 3, 0, 1, 2];
        assert!(MeshTopology::build(FaceMesh::new(&p, &[0, 3, 6, 9], &three)).is_err());
    }

    #[test]
    fn index_of_a_quarter_turn() {
        // Triangle whose vertices carry 0°, 30°, 60°: steps +30°, +30°, and 60°→0° = −60° ≡ +30°.
        let p = [DVec2::ZERO, DVec2::X, DVec2::Y];
        let m = FaceMesh::new(&p, &[0, 3], &[0, 1, 2]);
        let a = [0.0, 30f64.to_radians(), 60f64.to_radians()];
        assert_eq!(face_index_quarters(m, &a, 0), Ok(1));
        let r: Vec<f64> = a.iter().map(|x| -x).collect();
        assert_eq!(face_index_quarters(m, &r, 0), Ok(-1));
        assert!(face_index_quarters(m, &a, 1).is_err());
        assert!(face_index_quarters(m, &a[..2], 0).is_err());
        assert!(face_index_quarters(m, &[0.0, f64::NAN, 0.0], 0).is_err());
        let s = singularities(m, &a).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].index(), 0.25);
        assert!(singularities(m, &a[..2]).is_err());
    }
}
