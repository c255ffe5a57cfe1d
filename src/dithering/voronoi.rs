//! Voronoi cells and quadrature of a weight over them.
//!
//! [`cell_moments`] builds every cell directly, without a triangulation: the sites go into a
//! uniform bucket grid (about one per bucket), and each cell starts as a square of 1.25 local
//! spacings around its site (clipped to the shape's bbox) and is clipped in place by the bisector
//! half-planes of the sites in its bucket, the 8 around it, then rings of buckets of growing
//! radius (skipping buckets out of reach), until no unvisited site can cut it (every unvisited
//! site is farther than twice the cell's radius); if a side of the starting square survives, the
//! cell is rebuilt in a square twice as large, up to the bbox. The cells are independent, so they
//! are computed in parallel (rayon) and the result does not depend on the thread count (the
//! starting square depends only on the site and the grid). Of exact duplicates the lowest index
//! keeps the cell.
//! A cell whose bbox meets no boundary tile lies wholly in the shape: it is integrated by the
//! 3-point midpoint rule on each fan triangle (site, c_i, c_{i+1}) (exact for quadratic
//! integrands). Other cells do the same for each fan triangle that meets no boundary tile (and
//! drop it when it lies outside); the fan triangles the boundary may cross are subdivided into m²
//! pieces (piece edge ≈ d/8 of the local spacing, at most 16 per side) and integrated with the
//! shape mask at piece centroids, so mass outside the shape or in holes is 0.
//!
//! [`voronoi_cell_areas`] (measurement, unbounded cells matter) uses the spade Delaunay
//! triangulation: a cell is the polygon of the circumcentres of the triangles around its site.

use super::domain::Domain;
use crate::error::{Error, Result};
use glam::DVec2;
use rayon::prelude::*;
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

#[derive(Clone, Copy)]
struct Site {
    p: Point2<f64>,
    i: u32,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// Weighted moments of one cell. `mass` = ∫n; `centroid` = ∫w·x / ∫w (the site when mass = 0);
/// `axis`, `sigma`: principal direction and standard deviation along it; `sigma2`: standard
/// deviation across it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CellMoments {
    pub mass: f64,
    pub centroid: DVec2,
    pub axis: DVec2,
    pub sigma: f64,
    pub sigma2: f64,
}

fn triangulate(points: &[DVec2]) -> Result<(DelaunayTriangulation<Site>, Vec<u32>)> {
    let v: Vec<Site> = points.iter().enumerate().map(|(i, p)| Site { p: Point2::new(p.x, p.y), i: i as u32 }).collect();
    let tri =
        DelaunayTriangulation::<Site>::bulk_load_stable(v).map_err(|e| Error::Internal(format!("Delaunay of the sites failed: {e:?}")))?;
    let mut handle_of = vec![u32::MAX; points.len()];
    for vh in tri.vertices() {
        handle_of[vh.data().i as usize] = vh.fix().index() as u32;
    }
    Ok((tri, handle_of))
}

/// The Voronoi polygon of vertex `h` (CCW), or None when it touches the outer face.
fn cell_polygon(tri: &DelaunayTriangulation<Site>, h: u32, out: &mut Vec<DVec2>) -> bool {
    out.clear();
    let v = tri.vertex(FixedVertexHandle::from_index(h as usize));
    for e in v.out_edges() {
        match e.face().as_inner() {
            Some(f) => {
                let c = f.circumcenter();
                out.push(DVec2::new(c.x, c.y));
            }
            None => return false,
        }
    }
    out.len() >= 3
}

#[derive(Default, Clone, Copy)]
struct Acc {
    /// ∫n (the mass).
    mass: f64,
    /// ∫w, w = n^power: the weight of the centroid and second moments.
    m: f64,
    mx: DVec2,
    mxx: f64,
    mxy: f64,
    myy: f64,
}

impl Acc {
    #[inline]
    fn add(&mut self, p: DVec2, n: f64, da: f64, power: i32) {
        self.mass += n * da;
        let w = if power == 1 { n * da } else { n * n * da };
        self.m += w;
        self.mx += p * w;
        self.mxx += p.x * p.x * w;
        self.mxy += p.x * p.y * w;
        self.myy += p.y * p.y * w;
    }
}

/// Reorders `sites` along a Morton (Z-order) curve over `bbox` (stable, so deterministic): the
/// triangulation then stores neighbours close together, which roughly halves cache misses.
pub(crate) fn morton_sort(sites: &mut [DVec2], min: DVec2, max: DVec2) {
    let scale = DVec2::splat(65535.0) / (max - min).max(DVec2::splat(1e-300));
    let spread = |v: u32| {
        let mut x = v as u64 & 0xffff;
        x = (x | (x << 8)) & 0x00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333;
        (x | (x << 1)) & 0x5555_5555
    };
    // Stable by key, so the same order as a sequential sort for any thread count.
    sites.par_sort_by_cached_key(|p| {
        let q = ((*p - min) * scale).clamp(DVec2::ZERO, DVec2::splat(65535.0));
        spread(q.x as u32) | (spread(q.y as u32) << 1)
    });
}

/// Uniform bucket grid of the sites (CSR), for the direct cell construction.
struct SiteGrid {
    /// The box the cells are clipped to (the grid covers it).
    min: DVec2,
    max: DVec2,
    origin: DVec2,
    size: f64,
    inv: f64,
    nx: usize,
    ny: usize,
    /// `start[b]..start[b + 1]` indexes `idx`/`pos` of bucket b (row-major).
    start: Vec<u32>,
    /// Site index of each slot.
    idx: Vec<u32>,
    /// Site position of each slot (bucket order, for locality).
    pos: Vec<DVec2>,
    /// Scratch of the build (each site's bucket, the fill cursors), kept for reuse.
    bucket: Vec<u32>,
    fill: Vec<u32>,
}

/// The big arrays of a [`SiteGrid`], kept between Voronoi passes: reallocating (and faulting in)
/// tens of MB every LBG round costs more than the counting sort itself.
#[derive(Default)]
pub(crate) struct GridBuffers {
    start: Vec<u32>,
    idx: Vec<u32>,
    pos: Vec<DVec2>,
    bucket: Vec<u32>,
    fill: Vec<u32>,
}

impl SiteGrid {
    #[cfg(test)]
    fn new(sites: &[DVec2], min: DVec2, max: DVec2) -> SiteGrid {
        SiteGrid::with_buffers(sites, min, max, GridBuffers::default())
    }

    /// The grid of `sites` over [min, max], built in the arrays of `buf` (contents ignored).
    fn with_buffers(sites: &[DVec2], min: DVec2, max: DVec2, buf: GridBuffers) -> SiteGrid {
        let ext = (max - min).max(DVec2::splat(1e-300));
        // About one site per bucket (measured fastest: the 3×3 block then holds the nearest sites
        // and the rings beyond are mostly skipped by the reach test).
        let size = (ext.x * ext.y / sites.len().max(1) as f64).sqrt().max(ext.max_element() * 1e-6);
        let nx = ((ext.x / size).ceil() as usize).clamp(1, 1 << 15);
        let ny = ((ext.y / size).ceil() as usize).clamp(1, 1 << 15);
        let GridBuffers { mut start, mut idx, mut pos, mut bucket, mut fill } = buf;
        start.clear();
        start.resize(nx * ny + 1, 0);
        let mut g = SiteGrid {
            min,
            max,
            origin: min,
            size,
            inv: 1.0 / size,
            nx,
            ny,
            start,
            idx: Vec::new(),
            pos: Vec::new(),
            bucket: Vec::new(),
            fill: Vec::new(),
        };
        sites.par_iter().with_min_len(4096).map(|&p| g.bucket(p) as u32).collect_into_vec(&mut bucket);
        for &b in &bucket {
            g.start[b as usize + 1] += 1;
        }
        for b in 0..nx * ny {
            g.start[b + 1] += g.start[b];
        }
        fill.clear();
        fill.extend_from_slice(&g.start[..nx * ny]);
        // Every slot is written below.
        idx.clear();
        idx.resize(sites.len(), 0);
        pos.clear();
        pos.resize(sites.len(), DVec2::ZERO);
        for (i, &b) in bucket.iter().enumerate() {
            let k = fill[b as usize] as usize;
            fill[b as usize] += 1;
            idx[k] = i as u32;
            pos[k] = sites[i];
        }
        (g.idx, g.pos, g.bucket, g.fill) = (idx, pos, bucket, fill);
        g
    }

    /// The arrays back, for the next grid.
    fn into_buffers(self) -> GridBuffers {
        GridBuffers { start: self.start, idx: self.idx, pos: self.pos, bucket: self.bucket, fill: self.fill }
    }

    #[inline]
    fn cell_xy(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) * self.inv;
        ((q.x.max(0.0) as usize).min(self.nx - 1), (q.y.max(0.0) as usize).min(self.ny - 1))
    }

    #[inline]
    fn bucket(&self, p: DVec2) -> usize {
        let (x, y) = self.cell_xy(p);
        y * self.nx + x
    }

    /// Clips `poly` (the cell of site `i` at `p` so far, radius² `r2`) by the bisectors of the
    /// sites in the slots of buckets `b0..=b1` (one row, so contiguous in the CSR arrays). False
    /// when the cell is empty: `i` duplicates a lower-index site, or nothing is left.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn clip_buckets(&self, b0: usize, b1: usize, i: u32, p: DVec2, poly: &mut Vec<DVec2>, r2: &mut f64) -> bool {
        let slots = self.start[b0] as usize..self.start[b1 + 1] as usize;
        for (&j, &q) in self.idx[slots.clone()].iter().zip(&self.pos[slots]) {
            if j == i {
                continue;
            }
            let d = q - p;
            let dd = d.length_squared();
            if dd == 0.0 {
                if j < i {
                    return false;
                }
                continue;
            }
            // A site at distance δ can only cut the cell if δ < 2·radius.
            if dd < 4.0 * *r2 && clip_half_plane(poly, p, d, 0.5 * dd) {
                if poly.len() < 3 {
                    return false;
                }
                *r2 = radius2(poly, p);
            }
        }
        true
    }

    /// The Voronoi cell of site `i` at `p` clipped to the grid's box [min, max] (CCW) into `poly`;
    /// false when the cell is empty (an exact duplicate of a lower-index site).
    ///
    /// The cell is first built inside a square of half-size 1.25 local spacings around `p` (the
    /// spacing estimated from the sites in the 3×3 block of buckets), so that from the start only
    /// near sites pass the radius test; if an edge of that square survives the clipping, the
    /// cell reaches beyond it and is rebuilt in a square twice as large (at the end, the box).
    fn cell(&self, i: u32, p: DVec2, poly: &mut Vec<DVec2>) -> bool {
        const START: f64 = 1.25;
        let (min, max) = (self.min, self.max);
        let (bx, by) = self.cell_xy(p);
        let (x0, x1, y0, y1) = (bx.saturating_sub(1), (bx + 1).min(self.nx - 1), by.saturating_sub(1), (by + 1).min(self.ny - 1));
        let count: u32 = (y0..=y1).map(|y| self.start[y * self.nx + x1 + 1] - self.start[y * self.nx + x0]).sum();
        let area = ((x1 - x0 + 1) * (y1 - y0 + 1)) as f64 * self.size * self.size;
        let mut h = if count >= 4 { START * (area / count as f64).sqrt() } else { f64::INFINITY };
        loop {
            let (lo, hi) = (min.max(p - DVec2::splat(h)), max.min(p + DVec2::splat(h)));
            if !self.cell_in(i, p, lo, hi, poly) {
                return false;
            }
            let whole = lo == min && hi == max;
            // Vertices on a side of the square inside the box (exact: the crossing points on an
            // axis-parallel edge keep its coordinate).
            let cut_by_square = || {
                poly.iter().any(|v| {
                    (v.x == lo.x && lo.x > min.x)
                        || (v.x == hi.x && hi.x < max.x)
                        || (v.y == lo.y && lo.y > min.y)
                        || (v.y == hi.y && hi.y < max.y)
                })
            };
            if whole || !cut_by_square() {
                return true;
            }
            h *= 2.0;
        }
    }

    /// The Voronoi cell of site `i` at `p` clipped to the box [lo, hi] ⊆ [min, max] (CCW) into
    /// `poly`; false when the cell is empty (an exact duplicate of a lower-index site).
    ///
    /// The cell starts as the box and is clipped by the bisector with every site that can still
    /// cut it, bucket by bucket: the own bucket, its four edge neighbours, the four corners (so
    /// the nearest sites, which cut most, tend to come first and later ones mostly miss the
    /// radius test), then rings of buckets of radius 2, 3, ... (skipping buckets wholly out of
    /// reach) until every unvisited site is farther than twice the cell's radius. The cell is the
    /// intersection of the half-planes whatever the order; the order only changes rounding.
    fn cell_in(&self, i: u32, p: DVec2, min: DVec2, max: DVec2, poly: &mut Vec<DVec2>) -> bool {
        poly.clear();
        poly.extend_from_slice(&[min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)]);
        let mut r2 = radius2(poly, p);
        let (bx, by) = self.cell_xy(p);
        let (bx, by) = (bx as i64, by as i64);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        const FIRST: [(i64, i64); 9] = [(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)];
        for (dx, dy) in FIRST {
            let (cx, cy) = (bx + dx, by + dy);
            if cx >= 0 && cy >= 0 && cx < nx && cy < ny {
                let b = (cy * nx + cx) as usize;
                if !self.clip_buckets(b, b, i, p, poly, &mut r2) {
                    return false;
                }
            }
        }
        let (ox, oy) = (self.origin.x, self.origin.y);
        for k in 1i64.. {
            let (x0, x1, y0, y1) = (bx - k, bx + k, by - k, by + k);
            if k > 1 {
                if x0 < 0 && y0 < 0 && x1 >= nx && y1 >= ny {
                    break;
                }
                // Buckets wholly farther than 2·radius (with a wide margin over rounding) hold no
                // site that can cut the cell: skip them.
                let reach2 = 4.0 * r2 * (1.0 + 1e-6);
                let (cx0, cx1) = (x0.max(0) as usize, x1.min(nx - 1) as usize);
                for cy in y0.max(0)..=y1.min(ny - 1) {
                    let row = cy as usize * self.nx;
                    let ylo = oy + cy as f64 * self.size;
                    let dy = (ylo - p.y).max(p.y - (ylo + self.size)).max(0.0);
                    if dy * dy >= reach2 {
                        continue;
                    }
                    if cy == y0 || cy == y1 {
                        // The ring's top and bottom rows.
                        let rx = (reach2 - dy * dy).sqrt();
                        let a = cx0.max((((p.x - rx - ox) * self.inv).max(0.0) as usize).saturating_sub(1));
                        let b = cx1.min(((p.x + rx - ox) * self.inv).max(0.0) as usize + 1);
                        if a <= b && !self.clip_buckets(row + a, row + b, i, p, poly, &mut r2) {
                            return false;
                        }
                    } else {
                        // Only the two end columns in between.
                        let dx0 = p.x - (ox + (x0 + 1) as f64 * self.size);
                        if x0 >= 0 && dx0 * dx0 + dy * dy < reach2 {
                            let b = row + x0 as usize;
                            if !self.clip_buckets(b, b, i, p, poly, &mut r2) {
                                return false;
                            }
                        }
                        let dx1 = (ox + x1 as f64 * self.size) - p.x;
                        if x1 < nx && dx1 * dx1 + dy * dy < reach2 {
                            let b = row + x1 as usize;
                            if !self.clip_buckets(b, b, i, p, poly, &mut r2) {
                                return false;
                            }
                        }
                    }
                }
            }
            // Every unvisited site lies outside the block of rings 0..=k: farther than `gap`.
            let lo = self.origin + DVec2::new(x0 as f64, y0 as f64) * self.size;
            let hi = self.origin + DVec2::new((x1 + 1) as f64, (y1 + 1) as f64) * self.size;
            let mut gap = f64::INFINITY;
            if x0 > 0 {
                gap = gap.min(p.x - lo.x);
            }
            if y0 > 0 {
                gap = gap.min(p.y - lo.y);
            }
            if x1 < nx - 1 {
                gap = gap.min(hi.x - p.x);
            }
            if y1 < ny - 1 {
                gap = gap.min(hi.y - p.y);
            }
            // A site at distance δ can only cut the cell if δ < 2·radius (small safety margin).
            if 4.0 * r2 * (1.0 + 1e-9) <= gap * gap {
                break;
            }
        }
        poly.len() >= 3
    }
}

/// Largest squared distance from `p` to a vertex of `poly`.
#[inline(never)]
fn radius2(poly: &[DVec2], p: DVec2) -> f64 {
    let mut r = 0.0f64;
    for v in poly {
        let d = v.distance_squared(p);
        if d > r {
            r = d;
        }
    }
    r
}

/// Clips the convex CCW polygon `poly` to {x : (x − p)·d ≤ c}; returns whether anything was cut.
/// One pass finds the run of outside vertices (one cyclic run for a convex polygon), which is
/// replaced in place by the two crossing points; any other sign pattern (rounding on
/// near-collinear vertices) takes the general Sutherland–Hodgman pass.
#[inline]
fn clip_half_plane(poly: &mut Vec<DVec2>, p: DVec2, d: DVec2, c: f64) -> bool {
    let n = poly.len();
    let f = |v: DVec2| (v - p).dot(d) - c;
    let mut prev = f(poly[n - 1]);
    let last = prev;
    // s: first outside vertex of a run, e: its last one; with the values around them.
    let (mut s, mut e, mut runs, mut ends) = (0, 0, 0u32, 0u32);
    let (mut f_before, mut f_s, mut f_e, mut f_after) = (0.0, 0.0, 0.0, 0.0);
    for (i, &v) in poly.iter().enumerate() {
        let fi = f(v);
        if prev <= 0.0 {
            if fi > 0.0 {
                s = i;
                runs += 1;
                (f_before, f_s) = (prev, fi);
            }
        } else if fi <= 0.0 {
            e = if i == 0 { n - 1 } else { i - 1 };
            ends += 1;
            (f_e, f_after) = (prev, fi);
        }
        prev = fi;
    }
    if runs == 0 && ends == 0 {
        if last <= 0.0 {
            return false;
        }
        poly.clear();
        return true;
    }
    if runs != 1 || ends != 1 {
        let fs: Vec<f64> = poly.iter().map(|&v| f(v)).collect();
        clip_general(poly, &fs);
        return true;
    }
    let before = poly[if s == 0 { n - 1 } else { s - 1 }];
    let a = before + (poly[s] - before) * (f_before / (f_before - f_s));
    let ve = poly[e];
    let b = ve + (poly[if e + 1 == n { 0 } else { e + 1 }] - ve) * (f_e / (f_e - f_after));
    // Element moves by hand: the polygons are short.
    if s == e {
        // One vertex goes; a and b take its place.
        poly.push(DVec2::ZERO);
        for k in (s + 2..=n).rev() {
            poly[k] = poly[k - 1];
        }
        poly[s] = a;
        poly[s + 1] = b;
    } else if s < e {
        // Vertices s..=e go; a and b take their place.
        poly[s] = a;
        poly[s + 1] = b;
        let shift = e - s - 1;
        if shift > 0 {
            for k in e + 1..n {
                poly[k - shift] = poly[k];
            }
            poly.truncate(n - shift);
        }
    } else {
        // The run wraps: s..n and 0..=e go; the rest (e + 1..s), then a, b.
        let keep = s - e - 1;
        for k in 0..keep {
            poly[k] = poly[e + 1 + k];
        }
        poly.truncate(keep);
        poly.push(a);
        poly.push(b);
    }
    true
}

/// Sutherland–Hodgman pass of [`clip_half_plane`] for any sign pattern `fbuf` of `poly`.
#[cold]
fn clip_general(poly: &mut Vec<DVec2>, fbuf: &[f64]) {
    let n = poly.len();
    let mut out = Vec::with_capacity(n + 2);
    let (mut a, mut fa) = (poly[n - 1], fbuf[n - 1]);
    for (&b, &fb) in poly.iter().zip(fbuf) {
        if fa <= 0.0 {
            if fb <= 0.0 {
                out.push(b);
            } else {
                out.push(a + (b - a) * (fa / (fa - fb)));
            }
        } else if fb <= 0.0 {
            out.push(a + (b - a) * (fa / (fa - fb)));
            out.push(b);
        }
        a = b;
        fa = fb;
    }
    *poly = out;
}

/// Most pieces per side of a masked fan triangle. Near convergence a cell is about one spacing d
/// across, so d/8 pieces need ≤ ~8 per side; the cap only binds while cells are much larger
/// (the first LBG rounds), where finer pieces cost much and change little.
const MAX_PIECES_PER_SIDE: usize = 16;

/// Moments over every site's cell, masked to the shape: `mass` = ∫n with n = `weight`, centroid
/// and axis weighted by n^`power` (1 or 2). Sites must be inside the bbox.
pub(crate) fn cell_moments<W>(dom: &Domain, sites: &[DVec2], weight: &W, power: i32) -> Result<Vec<CellMoments>>
where
    W: Fn(DVec2) -> f64 + Sync,
{
    let mut out = Vec::new();
    cell_moments_into(dom, sites, None, weight, power, &mut GridBuffers::default(), &mut out);
    Ok(out)
}

/// [`cell_moments`] of the sites `subset` (indices into `sites`; every site when `None`) into
/// `out` (in subset order), the Voronoi cells still those of all `sites`. `grid` and `out` keep
/// their allocations from one call to the next.
pub(crate) fn cell_moments_into<W>(
    dom: &Domain,
    sites: &[DVec2],
    subset: Option<&[u32]>,
    weight: &W,
    power: i32,
    grid: &mut GridBuffers,
    out: &mut Vec<CellMoments>,
) where
    W: Fn(DVec2) -> f64 + Sync,
{
    let b = dom.bbox;
    let g = SiteGrid::with_buffers(sites, b.min, b.max, std::mem::take(grid));
    let init = || (Vec::with_capacity(32), Vec::with_capacity(32));
    match subset {
        None => (0..sites.len())
            .into_par_iter()
            .with_min_len(256)
            .map_init(init, |(clipped, mid), i| cell_moment(dom, &g, sites, weight, power, i, clipped, mid))
            .collect_into_vec(out),
        Some(subset) => subset
            .par_iter()
            .with_min_len(256)
            .map_init(init, |(clipped, mid), &i| cell_moment(dom, &g, sites, weight, power, i as usize, clipped, mid))
            .collect_into_vec(out),
    }
    *grid = g.into_buffers();
}

/// The moments of site `i`'s cell (see [`cell_moments`]); `clipped`, `mid` are scratch.
#[allow(clippy::too_many_arguments)]
#[inline]
fn cell_moment<W>(
    dom: &Domain,
    grid: &SiteGrid,
    sites: &[DVec2],
    weight: &W,
    power: i32,
    i: usize,
    clipped: &mut Vec<DVec2>,
    mid: &mut Vec<(DVec2, f64)>,
) -> CellMoments
where
    W: Fn(DVec2) -> f64,
{
    let s = sites[i];
    let none = CellMoments { mass: 0.0, centroid: s, axis: DVec2::X, sigma: 0.0, sigma2: 0.0 };
    if !grid.cell(i as u32, s, clipped) {
        return none;
    }
    let (mut lo, mut hi) = (clipped[0], clipped[0]);
    for p in clipped.iter() {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let interior = dom.box_clear(lo, hi);
    let mut acc = Acc::default();
    let n = clipped.len();
    if interior {
        // The midpoint (s + c_k)/2 is shared by the two fan triangles at c_k.
        mid.clear();
        mid.extend(clipped.iter().map(|&c| {
            let q = (s + c) * 0.5;
            (q, weight(q))
        }));
        // Each fan triangle gives a third of its area to its edge midpoint and to the
        // two shared midpoints; a shared midpoint's two thirds are summed first.
        let mut share_prev = 0.0; // from the triangle before vertex k
        let mut share_first = 0.0; // vertex 0's share from triangle 0
        for k in 0..n {
            let k2 = if k + 1 == n { 0 } else { k + 1 };
            let (p1, p2) = (clipped[k], clipped[k2]);
            let area = 0.5 * (p1 - s).perp_dot(p2 - s);
            let da = if area > 0.0 { area * (1.0 / 3.0) } else { 0.0 };
            if da > 0.0 {
                let q = (p1 + p2) * 0.5;
                acc.add(q, weight(q), da, power);
            }
            if k == 0 {
                share_first = da;
            } else {
                let w = share_prev + da;
                if w > 0.0 {
                    acc.add(mid[k].0, mid[k].1, w, power);
                }
            }
            share_prev = da;
        }
        let w = share_prev + share_first;
        if w > 0.0 {
            acc.add(mid[0].0, mid[0].1, w, power);
        }
    } else {
        let step = 0.125 / dom.n(s).sqrt();
        for k in 0..n {
            let (p1, p2) = (clipped[k], clipped[(k + 1) % n]);
            let area = 0.5 * (p1 - s).perp_dot(p2 - s);
            if !(area > 0.0) {
                continue;
            }
            // A fan triangle clear of the boundary is wholly in or out of the shape.
            if dom.box_clear(s.min(p1).min(p2), s.max(p1).max(p2)) {
                if dom.inside((s + p1 + p2) * (1.0 / 3.0)) {
                    let da = area * (1.0 / 3.0);
                    for q in [(s + p1) * 0.5, (p1 + p2) * 0.5, (s + p2) * 0.5] {
                        acc.add(q, weight(q), da, power);
                    }
                }
                continue;
            }
            let longest = s.distance(p1).max(s.distance(p2)).max(p1.distance(p2));
            let m = ((longest / step).ceil() as usize).clamp(1, MAX_PIECES_PER_SIDE);
            integrate_masked(dom, weight, power, s, p1, p2, area, m, &mut acc);
        }
    }
    if !(acc.m > 0.0 && acc.mass > 0.0) {
        return none;
    }
    let cen = acc.mx / acc.m;
    let sxx = (acc.mxx / acc.m - cen.x * cen.x).max(0.0);
    let syy = (acc.myy / acc.m - cen.y * cen.y).max(0.0);
    let sxy = acc.mxy / acc.m - cen.x * cen.y;
    let tr = 0.5 * (sxx + syy);
    let disc = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    let lam = tr + disc;
    let axis = if sxy.abs() > 1e-300 || sxx != syy {
        let v = DVec2::new(lam - syy, sxy);
        let v = if v.length_squared() > 0.0 { v } else { DVec2::new(sxy, lam - sxx) };
        v.normalize_or(DVec2::X)
    } else {
        DVec2::X
    };
    CellMoments { mass: acc.mass, centroid: cen, axis, sigma: lam.max(0.0).sqrt(), sigma2: (tr - disc).max(0.0).sqrt() }
}

/// Centroid rule on the m² sub-triangles of (a, b, c), masked by the shape.
#[allow(clippy::too_many_arguments)]
fn integrate_masked<W: Fn(DVec2) -> f64>(
    dom: &Domain,
    weight: &W,
    power: i32,
    a: DVec2,
    b: DVec2,
    c: DVec2,
    area: f64,
    m: usize,
    acc: &mut Acc,
) {
    let u = (b - a) / m as f64;
    let v = (c - a) / m as f64;
    let sub = area / (m * m) as f64;
    for i in 0..m {
        for j in 0..(m - i) {
            // Upward piece (i, j), (i+1, j), (i, j+1): centroid at (i + 1/3, j + 1/3).
            let q = a + u * (i as f64 + 1.0 / 3.0) + v * (j as f64 + 1.0 / 3.0);
            if dom.inside(q) {
                acc.add(q, weight(q), sub, power);
            }
            if i + j + 1 < m {
                // Downward piece (i+1, j), (i, j+1), (i+1, j+1): centroid at (i + 2/3, j + 2/3).
                let q = a + u * (i as f64 + 2.0 / 3.0) + v * (j as f64 + 2.0 / 3.0);
                if dom.inside(q) {
                    acc.add(q, weight(q), sub, power);
                }
            }
        }
    }
}

/// Area (mm²) of each point's Voronoi cell in the plain Delaunay triangulation of `points`;
/// `None` for unbounded (hull) cells, non-finite points and duplicates that lost their vertex.
/// Measured point density at a point = 1 / its cell area. Output has `points.len()` entries.
pub fn voronoi_cell_areas(points: &[DVec2]) -> Vec<Option<f64>> {
    let finite: Vec<(usize, DVec2)> =
        points.iter().copied().enumerate().filter(|(_, p)| p.is_finite() && p.abs().max_element() < 1e15).collect();
    let pts: Vec<DVec2> = finite.iter().map(|(_, p)| *p).collect();
    let mut out = vec![None; points.len()];
    let Ok((tri, handle_of)) = triangulate(&pts) else {
        return out;
    };
    let areas: Vec<Option<f64>> = (0..pts.len())
        .into_par_iter()
        .map_init(Vec::new, |poly, k| {
            let h = handle_of[k];
            if h == u32::MAX || !cell_polygon(&tri, h, poly) {
                return None;
            }
            let n = poly.len();
            let a: f64 = (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum::<f64>() * 0.5;
            Some(a)
        })
        .collect();
    for ((i, _), a) in finite.iter().zip(areas) {
        out[*i] = a;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_plane_clip_and_morton_order() {
        let mut sq = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        // Keep x ≤ 0.25: (x − 0)·(1, 0) ≤ 0.25.
        assert!(clip_half_plane(&mut sq, DVec2::ZERO, DVec2::X, 0.25));
        let area: f64 = (0..sq.len()).map(|i| sq[i].perp_dot(sq[(i + 1) % sq.len()])).sum::<f64>() * 0.5;
        assert!((area - 0.25).abs() < 1e-12, "area {area}");
        assert!(!clip_half_plane(&mut sq, DVec2::ZERO, DVec2::X, 0.5), "nothing beyond x = 0.5 is left");
        let mut pts = vec![DVec2::new(0.9, 0.9), DVec2::new(0.1, 0.1), DVec2::new(0.9, 0.1)];
        morton_sort(&mut pts, DVec2::ZERO, DVec2::ONE);
        assert_eq!(pts[0], DVec2::new(0.1, 0.1));
        assert_eq!(pts[2], DVec2::new(0.9, 0.9));
    }

    /// The in-place clip gives the general Sutherland–Hodgman polygon (up to a cyclic rotation)
    /// for random convex polygons and lines, including lines through vertices.
    #[test]
    fn in_place_clip_matches_the_general_pass() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for t in 0..20_000 {
            let n = rng.random_range(3..12);
            let mut ang: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * std::f64::consts::TAU).collect();
            ang.sort_by(f64::total_cmp);
            let poly: Vec<DVec2> = ang.iter().map(|a| DVec2::new(a.cos(), a.sin())).collect();
            let p = DVec2::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5) * 0.2;
            let d = DVec2::from_angle(rng.random::<f64>() * std::f64::consts::TAU);
            // Sometimes through a vertex exactly.
            let c = if t % 7 == 0 { (poly[0] - p).dot(d) } else { rng.random::<f64>() * 1.2 - 0.1 };
            let mut fast = poly.clone();
            let cut = clip_half_plane(&mut fast, p, d, c);
            let f: Vec<f64> = poly.iter().map(|&v| (v - p).dot(d) - c).collect();
            let mut general = poly.clone();
            if f.iter().any(|&x| x > 0.0) {
                clip_general(&mut general, &f);
            }
            assert_eq!(cut, f.iter().any(|&x| x > 0.0), "case {t}");
            assert_eq!(fast.len(), general.len(), "case {t}");
            if general.is_empty() {
                continue;
            }
            let g = general.len();
            let rotated = (0..g).any(|k| fast.iter().enumerate().all(|(m, v)| *v == general[(k + m) % g]));
            assert!(rotated, "case {t}: {fast:?} vs {general:?}");
        }
    }

    /// The direct cells agree with the Delaunay (circumcentre) cells wherever those are bounded
    /// and inside the box, on uniform, clustered and lattice (co-circular) sites with duplicates.
    #[test]
    fn direct_cells_match_delaunay_cells() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (min, max) = (DVec2::new(-3.0, 1.0), DVec2::new(7.0, 5.0));
        let mut sets: Vec<Vec<DVec2>> = Vec::new();
        sets.push((0..3000).map(|_| min + (max - min) * DVec2::new(rng.random(), rng.random())).collect());
        sets.push((0..3000).map(|_| min + (max - min) * DVec2::new(rng.random::<f64>().powi(4), rng.random())).collect());
        let mut lattice: Vec<DVec2> =
            (0..40).flat_map(|j| (0..40).map(move |i| DVec2::new(-2.9 + i as f64 * 0.25, 1.1 + j as f64 * 0.1))).collect();
        lattice.extend_from_slice(&lattice.clone()[..50]);
        sets.push(lattice);
        for (k, sites) in sets.iter().enumerate() {
            let grid = SiteGrid::new(sites, min, max);
            let areas = voronoi_cell_areas(sites);
            let mut poly = Vec::new();
            let mut checked = 0;
            for (i, &p) in sites.iter().enumerate() {
                let first = sites.iter().position(|q| *q == p).unwrap();
                let ok = grid.cell(i as u32, p, &mut poly);
                assert_eq!(ok, first == i, "set {k} site {i}: only the first of duplicates has a cell");
                if !ok {
                    continue;
                }
                let inside = poly.iter().all(|v| v.x > min.x + 1e-9 && v.x < max.x - 1e-9 && v.y > min.y + 1e-9 && v.y < max.y - 1e-9);
                let a: f64 = (0..poly.len()).map(|m| poly[m].perp_dot(poly[(m + 1) % poly.len()])).sum::<f64>() * 0.5;
                assert!(a > 0.0);
                if let (true, Some(b)) = (inside, areas[i]) {
                    assert!((a - b).abs() <= 1e-9 * b.max(1e-3), "set {k} site {i}: area {a} vs Delaunay {b}");
                    checked += 1;
                }
            }
            assert!(checked > sites.len() / 2, "set {k}: only {checked} cells compared");
        }
    }
}

#[cfg(test)]
mod bench {
    use super::*;

    /// `cargo test --release --lib bench_direct_cells -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn bench_direct_cells() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (min, max) = (DVec2::ZERO, DVec2::splat(150.0));
        let mut sites: Vec<DVec2> = (0..1_000_000).map(|_| min + (max - min) * DVec2::new(rng.random(), rng.random())).collect();
        morton_sort(&mut sites, min, max);
        for _ in 0..3 {
            let t = std::time::Instant::now();
            let grid = SiteGrid::new(&sites, min, max);
            let tg = t.elapsed().as_secs_f64();
            let a: f64 = (0..sites.len())
                .into_par_iter()
                .with_min_len(256)
                .map_init(Vec::new, |poly, i| if grid.cell(i as u32, sites[i], poly) { poly.len() as f64 } else { 0.0 })
                .sum();
            let tc = t.elapsed().as_secs_f64() - tg;
            let t = std::time::Instant::now();
            let (tri, _) = triangulate(&sites).unwrap();
            let tt = t.elapsed().as_secs_f64();
            eprintln!(
                "grid {tg:.3} s, cells {tc:.3} s (mean degree {:.3}); spade bulk_load_stable {tt:.3} s ({} vertices)",
                a / 1e6,
                tri.num_vertices()
            );
        }
    }
}
