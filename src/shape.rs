//! Stage 0 — the target shape: a polygon with holes, in millimetres.
//!
//! Rings are stored without a repeated closing point; the outer ring is counter-clockwise and
//! every hole clockwise (normalised on construction), so "inside" is always to the left of an
//! edge. Construction rejects what later stages cannot mesh: fewer than 3 distinct points,
//! non-finite coordinates, zero area, self-intersection or touching rings, holes outside the
//! outer ring, and holes that overlap or nest.
//!
//! Queries ([`TargetShape::contains`], [`TargetShape::signed_distance`]) are accelerated by a
//! uniform edge grid, so they cost O(1) on average for the shapes CAD hosts hand over.

use crate::error::{check_finite, Error, Result};
use glam::DVec2;

/// Largest absolute coordinate accepted, in mm (a 10 km part); keeps squared lengths exact enough.
pub const MAX_COORDINATE: f64 = 1.0e7;
/// Most vertices accepted over all rings of one shape.
pub const MAX_RING_VERTICES: usize = 10_000_000;

/// Axis-aligned box, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: DVec2,
    pub max: DVec2,
}

impl Aabb {
    /// Smallest box holding every point; `None` for an empty slice.
    pub fn from_points(points: &[DVec2]) -> Option<Aabb> {
        let first = *points.first()?;
        Some(points.iter().fold(Aabb { min: first, max: first }, |b, p| Aabb { min: b.min.min(*p), max: b.max.max(*p) }))
    }
    /// Width and height, mm.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
    /// Does the closed box hold `p`?
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// A validated polygon with holes (mm). Cheap to clone.
#[derive(Debug, Clone)]
pub struct TargetShape {
    outer: Vec<DVec2>,
    holes: Vec<Vec<DVec2>>,
    bbox: Aabb,
    grid: EdgeGrid,
}

/// Edge `i` of ring `r`: from `ring[i]` to `ring[(i + 1) % len]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeRef {
    /// 0 = outer ring, 1.. = hole `ring - 1`.
    pub ring: u32,
    pub index: u32,
}

/// The closest boundary point to a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryPoint {
    pub point: DVec2,
    pub edge: EdgeRef,
    /// Distance from the query, mm (≥ 0).
    pub distance: f64,
}

impl TargetShape {
    /// Builds a shape from an outer ring and hole rings (points in mm, any orientation, closing
    /// point optional). Consecutive duplicate points are dropped.
    ///
    /// Errors name the ring (`outer`, `holes[k]`) and the offending value.
    pub fn new(outer: &[DVec2], holes: &[Vec<DVec2>]) -> Result<TargetShape> {
        let total: usize = outer.len() + holes.iter().map(|h| h.len()).sum::<usize>();
        if total > MAX_RING_VERTICES {
            return Err(Error::out_of_range("ring vertex count", total as f64, 3.0, MAX_RING_VERTICES as f64));
        }
        let mut rings = Vec::with_capacity(1 + holes.len());
        rings.push(clean_ring("outer", outer)?);
        for (k, h) in holes.iter().enumerate() {
            rings.push(clean_ring(&format!("holes[{k}]"), h)?);
        }
        // Orientation: outer CCW, holes CW.
        for (r, ring) in rings.iter_mut().enumerate() {
            let a = signed_area(ring);
            if (r == 0) != (a > 0.0) {
                ring.reverse();
            }
        }
        let bbox = Aabb::from_points(&rings[0]).expect("outer ring has >= 3 points");
        let scale = bbox.size().max_element().max(1e-300);
        for (r, ring) in rings.iter().enumerate() {
            if is_collinear(ring) {
                return Err(Error::invalid(ring_name(r), "ring has zero area (all points collinear)"));
            }
        }
        let grid = EdgeGrid::build(&rings, bbox, scale);
        if let Some((e1, e2)) = grid.find_intersection(&rings) {
            let what = if e1.ring == e2.ring {
                format!("{} intersects itself: edge {} crosses or touches edge {}", ring_name(e1.ring as usize), e1.index, e2.index)
            } else {
                format!(
                    "{} edge {} crosses or touches {} edge {}",
                    ring_name(e1.ring as usize),
                    e1.index,
                    ring_name(e2.ring as usize),
                    e2.index
                )
            };
            return Err(Error::invalid(ring_name(e1.ring.max(e2.ring) as usize), what));
        }
        for (r, ring) in rings.iter().enumerate() {
            // Simple but of negligible area relative to its own extent: a sliver of width ~ulp.
            let a = signed_area(ring).abs();
            let ext = Aabb::from_points(ring).unwrap().size().max_element();
            if a.partial_cmp(&(1e-12 * ext * ext)) != Some(std::cmp::Ordering::Greater) {
                return Err(Error::invalid(ring_name(r), format!("ring has zero area ({a:e} mm²)")));
            }
        }
        // No edges cross, so one vertex per hole decides containment.
        for r in 1..rings.len() {
            let p = rings[r][0];
            if !point_in_ring(&rings[0], p) {
                return Err(Error::invalid(ring_name(r), format!("hole lies outside the outer ring (vertex ({}, {}))", p.x, p.y)));
            }
            for (q, other) in rings.iter().enumerate().skip(1) {
                if q != r && point_in_ring(other, p) {
                    return Err(Error::invalid(ring_name(r), format!("hole lies inside {}; holes must not overlap", ring_name(q))));
                }
            }
        }
        let mut it = rings.into_iter();
        let outer = it.next().unwrap();
        Ok(TargetShape { outer, holes: it.collect(), bbox, grid })
    }

    /// An axis-aligned rectangle with corner `min` and size `width × height` (mm).
    pub fn rectangle(min: DVec2, width: f64, height: f64) -> Result<TargetShape> {
        let o = [min, min + DVec2::new(width, 0.0), min + DVec2::new(width, height), min + DVec2::new(0.0, height)];
        TargetShape::new(&o, &[])
    }

    /// The paper's sample: a `size × size` square with its corner at the origin.
    pub fn square(size: f64) -> Result<TargetShape> {
        TargetShape::rectangle(DVec2::ZERO, size, size)
    }

    /// A regular `segments`-gon approximating a circle (for tests and examples).
    pub fn circle(center: DVec2, radius: f64, segments: usize) -> Result<TargetShape> {
        TargetShape::new(&circle_ring(center, radius, segments), &[])
    }

    /// Outer ring, counter-clockwise, no closing point.
    pub fn outer(&self) -> &[DVec2] {
        &self.outer
    }
    /// Hole rings, each clockwise, no closing point.
    pub fn holes(&self) -> &[Vec<DVec2>] {
        &self.holes
    }
    /// Ring `r` (0 = outer, k+1 = hole k).
    pub fn ring(&self, r: usize) -> &[DVec2] {
        if r == 0 {
            &self.outer
        } else {
            &self.holes[r - 1]
        }
    }
    /// Number of rings (1 + holes).
    pub fn ring_count(&self) -> usize {
        1 + self.holes.len()
    }
    /// Bounding box of the outer ring.
    pub fn bbox(&self) -> Aabb {
        self.bbox
    }
    /// Area in mm² (outer minus holes).
    pub fn area(&self) -> f64 {
        signed_area(&self.outer) + self.holes.iter().map(|h| signed_area(h)).sum::<f64>()
    }
    /// Total boundary length, mm.
    pub fn perimeter(&self) -> f64 {
        (0..self.ring_count()).map(|r| ring_length(self.ring(r))).sum()
    }
    /// The segment of edge `e` as (start, end).
    pub fn edge(&self, e: EdgeRef) -> (DVec2, DVec2) {
        let ring = self.ring(e.ring as usize);
        let i = e.index as usize;
        (ring[i], ring[(i + 1) % ring.len()])
    }

    /// Is `p` inside the shape (closed set: boundary points count as inside up to rounding)?
    pub fn contains(&self, p: DVec2) -> bool {
        if !self.bbox.contains(p) {
            return false;
        }
        self.grid.crossings_left(p, self) % 2 == 1
    }

    /// Signed distance to the boundary, mm: negative inside, positive outside, 0 on it.
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        let d = self.closest_boundary_point(p).distance;
        if self.contains(p) {
            -d
        } else {
            d
        }
    }

    /// The closest point on any ring to `p`.
    pub fn closest_boundary_point(&self, p: DVec2) -> BoundaryPoint {
        self.grid.closest(p, self)
    }
}

fn ring_name(r: usize) -> String {
    if r == 0 {
        "outer".to_string()
    } else {
        format!("holes[{}]", r - 1)
    }
}

fn clean_ring(name: &str, pts: &[DVec2]) -> Result<Vec<DVec2>> {
    let mut out: Vec<DVec2> = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        check_finite(format_args!("{name}[{i}].x"), p.x)?;
        check_finite(format_args!("{name}[{i}].y"), p.y)?;
        if p.x.abs() > MAX_COORDINATE || p.y.abs() > MAX_COORDINATE {
            return Err(Error::out_of_range(format!("{name}[{i}]"), p.x.abs().max(p.y.abs()), -MAX_COORDINATE, MAX_COORDINATE));
        }
        if out.last() != Some(p) {
            out.push(*p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    if out.len() < 3 {
        return Err(Error::invalid(name, format!("needs at least 3 distinct points, got {}", out.len())));
    }
    Ok(out)
}

/// Shoelace area, positive for counter-clockwise rings (mm²).
pub fn signed_area(ring: &[DVec2]) -> f64 {
    let n = ring.len();
    let o = ring[0];
    (0..n).map(|i| (ring[i] - o).perp_dot(ring[(i + 1) % n] - o)).sum::<f64>() * 0.5
}

/// True when every vertex lies on the line through the first vertex and the one farthest from it.
fn is_collinear(ring: &[DVec2]) -> bool {
    let p0 = ring[0];
    let far = ring.iter().copied().max_by(|a, b| a.distance_squared(p0).total_cmp(&b.distance_squared(p0))).unwrap();
    let len2 = far.distance_squared(p0);
    ring.iter().all(|&p| {
        let c = (far - p0).perp_dot(p - p0);
        c * c <= 1e-24 * len2 * len2
    })
}

/// Length of a closed ring, mm.
pub fn ring_length(ring: &[DVec2]) -> f64 {
    (0..ring.len()).map(|i| ring[i].distance(ring[(i + 1) % ring.len()])).sum()
}

/// Vertices of a regular `segments`-gon, counter-clockwise.
pub fn circle_ring(center: DVec2, radius: f64, segments: usize) -> Vec<DVec2> {
    (0..segments)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / segments as f64;
            center + radius * DVec2::new(t.cos(), t.sin())
        })
        .collect()
}

/// Even-odd test against one ring.
pub fn point_in_ring(ring: &[DVec2], p: DVec2) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if crosses_ray(a, b, p) {
            inside = !inside;
        }
    }
    inside
}

/// Does the edge a→b cross the horizontal ray from `p` towards −x? Half-open in y so a vertex
/// on the ray is counted once.
#[inline]
fn crosses_ray(a: DVec2, b: DVec2, p: DVec2) -> bool {
    if (a.y > p.y) == (b.y > p.y) {
        return false;
    }
    let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
    x < p.x
}

/// Closest point to `p` on segment a–b.
#[inline]
pub fn closest_on_segment(a: DVec2, b: DVec2, p: DVec2) -> DVec2 {
    let d = b - a;
    let len2 = d.length_squared();
    if len2 == 0.0 {
        return a;
    }
    a + d * ((p - a).dot(d) / len2).clamp(0.0, 1.0)
}

/// Exact-sign orientation of (a, b, c): > 0 counter-clockwise, < 0 clockwise, 0 collinear
/// (Shewchuk's adaptive predicate).
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(robust::Coord { x: a.x, y: a.y }, robust::Coord { x: b.x, y: b.y }, robust::Coord { x: c.x, y: c.y })
}

/// Exact test: do closed segments a–b and c–d share any point?
pub fn segments_intersect(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    let on = |p: DVec2, q: DVec2, r: DVec2| r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on(a, b, c)) || (o2 == 0.0 && on(a, b, d)) || (o3 == 0.0 && on(c, d, a)) || (o4 == 0.0 && on(c, d, b))
}

/// Uniform grid over the bounding box; each cell lists the edges whose bounding box overlaps it.
#[derive(Debug, Clone)]
struct EdgeGrid {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// CSR layout: edges of cell c are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<EdgeRef>,
}

impl EdgeGrid {
    fn build(rings: &[Vec<DVec2>], bbox: Aabb, scale: f64) -> EdgeGrid {
        let n_edges: usize = rings.iter().map(|r| r.len()).sum();
        let side = ((n_edges as f64).sqrt().ceil() as usize).clamp(1, 2048);
        let cell = (scale / side as f64) * (1.0 + 1e-9);
        let size = bbox.size();
        let nx = ((size.x / cell).floor() as usize + 1).min(4096);
        let ny = ((size.y / cell).floor() as usize + 1).min(4096);
        let mut g = EdgeGrid { origin: bbox.min, cell, nx, ny, start: vec![0; nx * ny + 1], items: Vec::new() };
        // Two passes (count, fill) keep the layout flat.
        for pass in 0..2 {
            let mut fill: Vec<u32> = if pass == 1 { g.start[..nx * ny].to_vec() } else { Vec::new() };
            if pass == 1 {
                g.items = vec![EdgeRef { ring: 0, index: 0 }; g.start[nx * ny] as usize];
            }
            for (r, ring) in rings.iter().enumerate() {
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    let (x0, y0) = g.cell_of(a.min(b));
                    let (x1, y1) = g.cell_of(a.max(b));
                    for cy in y0..=y1 {
                        for cx in x0..=x1 {
                            let c = cy * nx + cx;
                            if pass == 0 {
                                g.start[c + 1] += 1;
                            } else {
                                g.items[fill[c] as usize] = EdgeRef { ring: r as u32, index: i as u32 };
                                fill[c] += 1;
                            }
                        }
                    }
                }
            }
            if pass == 0 {
                for c in 0..nx * ny {
                    g.start[c + 1] += g.start[c];
                }
            }
        }
        g
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell;
        let cx = if q.x.is_finite() { (q.x.floor().max(0.0) as usize).min(self.nx - 1) } else { 0 };
        let cy = if q.y.is_finite() { (q.y.floor().max(0.0) as usize).min(self.ny - 1) } else { 0 };
        (cx, cy)
    }

    fn cell_edges(&self, cx: usize, cy: usize) -> &[EdgeRef] {
        let c = cy * self.nx + cx;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Any pair of non-adjacent edges that share a point (adjacent edges sharing more than
    /// their common vertex count too).
    fn find_intersection(&self, rings: &[Vec<DVec2>]) -> Option<(EdgeRef, EdgeRef)> {
        let seg = |e: EdgeRef| {
            let r = &rings[e.ring as usize];
            (r[e.index as usize], r[(e.index as usize + 1) % r.len()])
        };
        for cy in 0..self.ny {
            for cx in 0..self.nx {
                let es = self.cell_edges(cx, cy);
                for (k, &e1) in es.iter().enumerate() {
                    for &e2 in &es[k + 1..] {
                        let (a, b) = seg(e1);
                        let (c, d) = seg(e2);
                        let n = rings[e1.ring as usize].len() as u32;
                        let adjacent = e1.ring == e2.ring && ((e1.index + 1) % n == e2.index || (e2.index + 1) % n == e1.index);
                        let hit = if adjacent {
                            // Consecutive edges share one vertex; they intersect more only when they fold back.
                            let (p, q, s) = if (e1.index + 1) % n == e2.index { (a, b, d) } else { (c, d, b) };
                            orient(p, q, s) == 0.0 && (s - q).dot(p - q) > 0.0
                        } else {
                            segments_intersect(a, b, c, d)
                        };
                        if hit {
                            return Some(if e1.ring < e2.ring || (e1.ring == e2.ring && e1.index < e2.index) {
                                (e1, e2)
                            } else {
                                (e2, e1)
                            });
                        }
                    }
                }
            }
        }
        None
    }

    /// Crossings of the ray from `p` to −x with all rings, using the cells of p's row left of p.
    fn crossings_left(&self, p: DVec2, shape: &TargetShape) -> usize {
        let (cx, cy) = self.cell_of(p);
        let mut count = 0;
        for x in 0..=cx {
            for &e in self.cell_edges(x, cy) {
                let (a, b) = shape.edge(e);
                // An edge spanning several cells of the row is listed in each: count it only in
                // the cell that holds its crossing point (or the last one left of p).
                if crosses_ray(a, b, p) {
                    let xc = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                    let (cell_x, _) = self.cell_of(DVec2::new(xc, p.y));
                    if cell_x.min(cx) == x {
                        count += 1;
                    }
                }
            }
        }
        count
    }

    fn closest(&self, p: DVec2, shape: &TargetShape) -> BoundaryPoint {
        let mut best = BoundaryPoint { point: p, edge: EdgeRef { ring: 0, index: 0 }, distance: f64::INFINITY };
        let (cx, cy) = self.cell_of(p);
        // Distance from p to the grid box, so rings of cells are searched from where p projects.
        let max_ring = self.nx.max(self.ny);
        for ring in 0..=max_ring {
            let x0 = cx.saturating_sub(ring);
            let y0 = cy.saturating_sub(ring);
            let x1 = (cx + ring).min(self.nx - 1);
            let y1 = (cy + ring).min(self.ny - 1);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if ring > 0 && x != x0 && x != x1 && y != y0 && y != y1 {
                        continue;
                    }
                    if ring > 0 && !(x == cx + ring || x + ring == cx || y == cy + ring || y + ring == cy) {
                        continue;
                    }
                    for &e in self.cell_edges(x, y) {
                        let (a, b) = shape.edge(e);
                        let q = closest_on_segment(a, b, p);
                        let d = q.distance(p);
                        if d < best.distance {
                            best = BoundaryPoint { point: q, edge: e, distance: d };
                        }
                    }
                }
            }
            // Every unvisited cell is at least `ring * cell` from p's cell (p may sit outside the
            // grid; then its offset from the clamped cell adds to that bound conservatively).
            let outside = (p - self.origin).min(DVec2::ZERO).abs()
                + (p - self.origin - DVec2::new(self.nx as f64, self.ny as f64) * self.cell).max(DVec2::ZERO);
            if best.distance <= ring as f64 * self.cell + outside.min_element() {
                break;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn square_ring(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![v(x, y), v(x + s, y), v(x + s, y + s), v(x, y + s)]
    }

    #[test]
    fn orientation_area_and_queries() {
        let mut outer = square_ring(0.0, 0.0, 10.0);
        outer.reverse();
        let s = TargetShape::new(&outer, &[square_ring(2.0, 2.0, 2.0), square_ring(6.0, 6.0, 3.0)]).unwrap();
        assert!(signed_area(s.outer()) > 0.0);
        assert!(s.holes().iter().all(|h| signed_area(h) < 0.0));
        assert!((s.area() - (100.0 - 4.0 - 9.0)).abs() < 1e-12);
        assert!((s.perimeter() - (40.0 + 8.0 + 12.0)).abs() < 1e-12);
        assert!(s.contains(v(1.0, 1.0)));
        assert!(!s.contains(v(3.0, 3.0)), "inside hole 0");
        assert!(!s.contains(v(7.0, 8.0)), "inside hole 1");
        assert!(!s.contains(v(11.0, 1.0)));
        assert!((s.signed_distance(v(1.0, 1.0)) + 1.0).abs() < 1e-12);
        assert!((s.signed_distance(v(3.0, 3.0)) - 1.0).abs() < 1e-12);
        assert!((s.signed_distance(v(13.0, 14.0)) - 5.0).abs() < 1e-12);
        assert!((s.signed_distance(v(-100.0, 5.0)) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn queries_match_brute_force_on_a_many_sided_ring() {
        // A star with 400 vertices exercises the grid with edges spanning many cells.
        let n = 400;
        let ring: Vec<DVec2> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                let r = if i % 2 == 0 { 50.0 } else { 20.0 };
                v(r * t.cos(), r * t.sin())
            })
            .collect();
        let s = TargetShape::new(&ring, &[circle_ring(v(0.0, 0.0), 5.0, 7)]).unwrap();
        let mut state = 12345u64;
        for _ in 0..5000 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let x = ((state >> 11) as f64 / (1u64 << 53) as f64) * 140.0 - 70.0;
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let y = ((state >> 11) as f64 / (1u64 << 53) as f64) * 140.0 - 70.0;
            let p = v(x, y);
            let brute_in = point_in_ring(s.outer(), p) && !point_in_ring(&s.holes()[0], p);
            assert_eq!(s.contains(p), brute_in, "contains at {p:?}");
            let brute_d = (0..s.ring_count())
                .flat_map(|r| {
                    let ring = s.ring(r).to_vec();
                    (0..ring.len()).map(move |i| closest_on_segment(ring[i], ring[(i + 1) % ring.len()], p).distance(p))
                })
                .fold(f64::INFINITY, f64::min);
            assert!((s.closest_boundary_point(p).distance - brute_d).abs() < 1e-9, "distance at {p:?}");
        }
    }

    #[test]
    fn rejects_bad_shapes_with_named_errors() {
        let err = |o: &[DVec2], h: &[Vec<DVec2>]| TargetShape::new(o, h).unwrap_err().to_string();
        assert!(err(&[v(0., 0.), v(1., 0.), v(1., 0.)], &[]).contains("at least 3 distinct points"));
        assert!(err(&[v(0., 0.), v(1., 0.), v(f64::NAN, 1.)], &[]).contains("outer[2].x"));
        assert!(err(&[v(0., 0.), v(1., 0.), v(1., f64::INFINITY)], &[]).contains("not finite"));
        assert!(err(&[v(0., 0.), v(1., 0.), v(2., 0.)], &[]).contains("zero area"));
        // Bow tie.
        assert!(err(&[v(0., 0.), v(1., 1.), v(1., 0.), v(0., 1.)], &[]).contains("intersects itself"));
        // Ring touching itself at a vertex.
        assert!(err(&[v(0., 0.), v(4., 0.), v(2., 2.), v(4., 4.), v(0., 4.), v(2., 2.)], &[]).contains("intersects itself"));
        let outer = square_ring(0.0, 0.0, 10.0);
        assert!(err(&outer, &[square_ring(20.0, 20.0, 1.0)]).contains("outside the outer ring"));
        assert!(err(&outer, &[square_ring(8.0, 8.0, 4.0)]).contains("crosses or touches"));
        assert!(err(&outer, &[square_ring(2.0, 2.0, 3.0), square_ring(3.0, 3.0, 3.0)]).contains("holes[1]"));
        assert!(err(&outer, &[square_ring(1.0, 1.0, 6.0), square_ring(2.0, 2.0, 1.0)]).contains("must not overlap"));
        assert!(err(&outer, &[vec![v(1., 1.), v(2., 1.)]]).contains("holes[0]"));
        assert!(err(&[v(0., 0.), v(1e8, 0.), v(0., 1.)], &[]).contains("outside"));
    }

    #[test]
    fn closing_point_and_duplicates_are_dropped() {
        let s = TargetShape::new(&[v(0., 0.), v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.), v(0., 0.)], &[]).unwrap();
        assert_eq!(s.outer().len(), 4);
        assert!((s.area() - 1.0).abs() < 1e-15);
    }
}
