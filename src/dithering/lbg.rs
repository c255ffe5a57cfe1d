//! Weighted Linde–Buzo–Gray stippling (Deussen, Spicker, Zheng 2017), density-exact.
//!
//! The unit of mass is one point: a cell's mass is ∫n over it (masked to the shape). Starting from
//! a few points drawn ∝ n, every iteration computes the Voronoi cells and, per site in order:
//! mass < 1 − h/2 → removed; mass > 1 + h/2 → split into two points at centroid ± 0.8σ along the
//! cell's principal axis (the centroids of the two halves of a uniform ellipse); otherwise moved
//! to the weighted centroid. h = h₀ + i·Δh widens every iteration (as in the authors' code; a
//! round that splits in four, below, counts twice), which guarantees termination; the loop stops when at most a fraction [`STOP_FRACTION`] of the cells
//! would split or be removed (none below 10⁴ points; [`STOP_FRACTION_LARGE`] from 10⁵ points on),
//! or at the cap. At 10⁶ points the last few
//! iterations change only tens of cells out of a million, each costing a full Voronoi pass; the
//! count adjustment and the relaxations below absorb them. The converged round's cells go
//! straight to the count adjustment (its few splits and removals are superseded by it), so no
//! Voronoi pass is spent twice on the same sites.
//!
//! From 10⁵ requested points on, a cell heavier than twice the split threshold splits in four at
//! once (the quadrant centroids), standing for the two rounds of halving it would take: growth
//! then spends its passes at ¼, 1/16, … of the final count instead of ½, ¼, …, which at 10⁶
//! points saves about one full-size pass.
//!
//! Count: after convergence the count is brought to exactly the requested count by splitting the
//! heaviest or removing the lightest cells while the others move to their centroids, followed by
//! a move-only (Lloyd) relaxation with the weight n; from 10⁵ points on that last round only
//! relaxes the sites near the adjustment's removals and splits (the others were just moved to
//! their centroids), a fraction of a full pass (on the stage benchmark's map at 10⁶ points the
//! last growth round overshoots to 1.05·10⁶, and the 50,000 removals leave 44 % of the sites
//! to relax). Every moved, split or new point is checked
//! against the shape and the boundary clearance and pushed back inside when needed (a point that
//! cannot be placed keeps its previous valid position).

use super::domain::Domain;
use super::voronoi::{cell_moments_into, morton_sort, CellMoments, GridBuffers};
use super::DitherOptions;
use crate::error::Result;
use crate::progress::Progress;
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Points to start from (fewer when fewer are asked for).
const INITIAL_POINTS: usize = 16;
/// Stop when `changes ≤ STOP_FRACTION · sites` (so `changes = 0` below 10⁴ sites).
pub(crate) const STOP_FRACTION: f64 = 1e-4;
/// From [`LARGE_SITES`] sites on, stop when `changes ≤ STOP_FRACTION_LARGE · sites`: the count
/// adjustment and the Lloyd round absorb those few cells. Measured on the 150 mm ramp (seed 7):
/// density exponent 1.0021 → 0.9991 at 10⁶ points (21 → 19 Voronoi passes), 1.0162 → 1.0165 at
/// 10⁵ (18 → 17); on the stage benchmark's map at 10⁶ it saves two full-size passes.
pub(crate) const STOP_FRACTION_LARGE: f64 = 2e-3;
/// See [`STOP_FRACTION_LARGE`].
pub(crate) const LARGE_SITES: usize = 100_000;
/// Rounds of the count phase: the adjustment with a move, then move-only (Lloyd) rounds.
const RELAX_ITERATIONS: usize = 2;
/// Half-width, in local spacings, of the box around each removed or split point whose sites the
/// local move-only round relaxes (the cell's first ring of neighbours is about one spacing away).
const NEAR_SPACINGS: f64 = 2.0;

/// What one site becomes: up to four points.
#[derive(Clone, Copy)]
struct Out {
    points: [DVec2; 4],
    len: u8,
}

impl Out {
    const NONE: Out = Out { points: [DVec2::ZERO; 4], len: 0 };
    fn one(p: DVec2) -> Out {
        Out { points: [p, DVec2::ZERO, DVec2::ZERO, DVec2::ZERO], len: 1 }
    }
}

fn split(dom: &Domain, site: DVec2, c: &CellMoments) -> Out {
    let off = c.axis * (0.8 * c.sigma);
    let a = dom.fix(c.centroid + off);
    let b = dom.fix(c.centroid - off);
    match (a, b) {
        (Some(a), Some(b)) if a != b => Out { points: [a, b, DVec2::ZERO, DVec2::ZERO], len: 2 },
        (Some(a), _) | (_, Some(a)) => Out::one(a),
        _ => Out::one(site),
    }
}

/// A split in four, for a cell so heavy that both halves of [`split`] would split again: at the
/// centroids of the quadrants of a uniform ellipse of the cell's moments (≈ ±0.8σ along each
/// principal axis, as [`split`] does along one).
fn split4(dom: &Domain, site: DVec2, c: &CellMoments) -> Out {
    let (u, v) = (c.axis * (0.8 * c.sigma), c.axis.perp() * (0.8 * c.sigma2));
    let mut out = Out::NONE;
    for q in [c.centroid + u + v, c.centroid - u + v, c.centroid - u - v, c.centroid + u - v] {
        if let Some(p) = dom.fix(q) {
            if !out.points[..out.len as usize].contains(&p) {
                out.points[out.len as usize] = p;
                out.len += 1;
            }
        }
    }
    if out.len == 0 {
        Out::one(site)
    } else {
        out
    }
}

fn moved(dom: &Domain, site: DVec2, c: &CellMoments) -> DVec2 {
    if c.mass > 0.0 {
        dom.fix(c.centroid).unwrap_or(site)
    } else {
        site
    }
}

/// The points of `outs`, in order, into `next` (its allocation kept).
fn flatten_into(outs: &[Out], next: &mut Vec<DVec2>) {
    next.clear();
    for o in outs {
        next.extend_from_slice(&o.points[..o.len as usize]);
    }
}

/// Indices (ascending) of the sites within about [`NEAR_SPACINGS`] local spacings (per axis) of
/// a point of `touched`, found through a bucket grid of about one site per bucket.
fn near(dom: &Domain, sites: &[DVec2], touched: &[DVec2]) -> Vec<u32> {
    let (min, max) = (dom.bbox.min, dom.bbox.max);
    let ext = (max - min).max(DVec2::splat(1e-300));
    let size = (ext.x * ext.y / sites.len().max(1) as f64).sqrt().max(ext.max_element() * 1e-6);
    let nx = ((ext.x / size).ceil() as usize).clamp(1, 1 << 15);
    let ny = ((ext.y / size).ceil() as usize).clamp(1, 1 << 15);
    let bucket = |p: DVec2| {
        let q = (p - min) / size;
        // NaN and negative go to 0, +∞ to the last bucket.
        ((q.x.max(0.0) as usize).min(nx - 1), (q.y.max(0.0) as usize).min(ny - 1))
    };
    let mut mark = vec![false; nx * ny];
    for &p in touched {
        let r = DVec2::splat(NEAR_SPACINGS / dom.n(p).sqrt());
        let ((x0, y0), (x1, y1)) = (bucket(p - r), bucket(p + r));
        for y in y0..=y1 {
            mark[y * nx + x0..=y * nx + x1].fill(true);
        }
    }
    (0..sites.len() as u32)
        .into_par_iter()
        .with_min_len(4096)
        .filter(|&k| {
            let (x, y) = bucket(sites[k as usize]);
            mark[y * nx + x]
        })
        .collect()
}

pub(crate) fn run(dom: &Domain, o: &DitherOptions, requested: usize, progress: &mut Progress) -> Result<(Vec<DVec2>, usize, bool)> {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let mut sites = dom.sample(INITIAL_POINTS.min(requested), &mut rng);
    if sites.is_empty() {
        // Nothing admissible was drawn: fall back to projecting the bbox centre.
        sites.extend(dom.fix((dom.bbox.min + dom.bbox.max) * 0.5));
    }
    let weight = |p: DVec2| dom.n(p);
    // Mass and centroid both weighted by n, as in the reference algorithm.
    let power = 1;
    let mut iterations = 0;
    let mut converged = false;
    let total_iters = o.lbg_max_iterations + RELAX_ITERATIONS;
    let mut sorted_len = 0;
    // Buffers of the rounds, reused (at 10⁶ sites they are tens of MB each).
    let mut grid = GridBuffers::default();
    let mut cells: Vec<CellMoments> = Vec::new();
    let mut outs: Vec<Out> = Vec::new();
    let mut next: Vec<DVec2> = Vec::new();
    // `cells` are those of `sites` (the converged round's), for the count adjustment.
    let mut carried = false;
    // From 10⁵ requested points on, a cell heavier than twice the split threshold splits in four
    // at once: the two rounds of halving it would take, for one Voronoi pass (while growing, at
    // a quarter of the sites; halving would spend passes at a quarter and at a half of them).
    let quarters = requested >= LARGE_SITES;
    // Stage of the hysteresis schedule: one per round, two for a round that split in four (the
    // two rounds it stands for), so the band at a given count stays where halving puts it.
    let mut stage = 0;
    for _ in 0..o.lbg_max_iterations {
        let h = o.lbg_hysteresis + stage as f64 * o.lbg_hysteresis_step;
        // Spatial order for locality; once the count settles, splits and moves keep the order
        // nearly spatial, so it is redone only after growth.
        if sites.len() > sorted_len + sorted_len / 20 {
            morton_sort(&mut sites, dom.bbox.min, dom.bbox.max);
            sorted_len = sites.len();
        }
        let (lo, hi) = (1.0 - 0.5 * h, 1.0 + 0.5 * h);
        cell_moments_into(dom, &sites, None, &weight, power, &mut grid, &mut cells);
        let changes = cells.par_iter().with_min_len(4096).filter(|c| c.mass < lo || c.mass > hi).count();
        let four = if quarters { 2.0 * hi } else { f64::INFINITY };
        stage += if quarters && cells.par_iter().with_min_len(4096).any(|c| c.mass > four) { 2 } else { 1 };
        let stop = if sites.len() >= LARGE_SITES { STOP_FRACTION_LARGE } else { STOP_FRACTION };
        if changes as f64 <= stop * sites.len() as f64 {
            // Converged: the count adjustment below starts from these cells (its removals and
            // splits supersede the few this round would make).
            converged = true;
            carried = true;
            iterations += 1;
            progress.report(iterations as f64 / total_iters as f64)?;
            break;
        }
        // Per site (in parallel, collected in order): removed, split or moved.
        sites
            .par_iter()
            .zip(&cells)
            .with_min_len(1024)
            .map(|(s, c)| {
                if c.mass < lo {
                    Out::NONE
                } else if c.mass > four {
                    split4(dom, *s, c)
                } else if c.mass > hi {
                    split(dom, *s, c)
                } else {
                    Out::one(moved(dom, *s, c))
                }
            })
            .collect_into_vec(&mut outs);
        flatten_into(&outs, &mut next);
        if next.is_empty() {
            // Everything was too light (a tiny target): keep the heaviest cell.
            let k = (0..cells.len()).max_by(|&a, &b| cells[a].mass.total_cmp(&cells[b].mass)).unwrap_or(0);
            next.push(moved(dom, sites[k], &cells[k]));
        }
        std::mem::swap(&mut sites, &mut next);
        iterations += 1;
        progress.report(iterations as f64 / total_iters as f64)?;
    }
    // Exact count: split the heaviest / remove the lightest cells, then relax.
    // The removed sites and the split points of the adjustment (for a local last round).
    let mut touched: Vec<DVec2> = Vec::new();
    for r in 0..RELAX_ITERATIONS {
        if std::mem::take(&mut carried) {
            // `cells` are the converged round's.
        } else if r > 0 && sites.len() >= LARGE_SITES {
            // Move-only round at 10⁵+ sites: the adjustment's removals and splits are scattered
            // cells, and every other site was just moved to its centroid, so only the sites near
            // them are relaxed again (on the stage benchmark at 10⁶: 441,000 of the 10⁶ sites,
            // around 50,000 removals; a full pass would take every site).
            let active = near(dom, &sites, &touched);
            iterations += 1;
            cell_moments_into(dom, &sites, Some(&active), &weight, power, &mut grid, &mut cells);
            next.clear();
            active.par_iter().zip(&cells).with_min_len(1024).map(|(&k, c)| moved(dom, sites[k as usize], c)).collect_into_vec(&mut next);
            for (&k, &p) in active.iter().zip(&next) {
                sites[k as usize] = p;
            }
            progress.report(iterations as f64 / total_iters as f64)?;
            continue;
        } else {
            iterations += 1;
            cell_moments_into(dom, &sites, None, &weight, power, &mut grid, &mut cells);
        }
        let mut remove = vec![false; sites.len()];
        let mut split_it = vec![false; sites.len()];
        if r == 0 {
            // The lightest (heaviest) cells by mass, ties by index: a total order, so selecting
            // them gives the same set as sorting.
            let cmp = |a: &usize, b: &usize| cells[*a].mass.total_cmp(&cells[*b].mass).then(a.cmp(b));
            let mut order: Vec<usize> = (0..sites.len()).collect();
            if sites.len() > requested {
                let k = sites.len() - requested;
                order.select_nth_unstable_by(k, cmp);
                for &i in &order[..k] {
                    remove[i] = true;
                }
            } else {
                let need = (requested - sites.len()).min(sites.len());
                let k = sites.len() - need;
                if k > 0 && need > 0 {
                    order.select_nth_unstable_by(k, cmp);
                }
                for &i in &order[k..] {
                    split_it[i] = true;
                }
            }
        }
        (0..sites.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(|k| {
                if remove[k] {
                    Out::NONE
                } else if split_it[k] {
                    split(dom, sites[k], &cells[k])
                } else {
                    Out::one(moved(dom, sites[k], &cells[k]))
                }
            })
            .collect_into_vec(&mut outs);
        if r == 0 {
            touched.clear();
            for k in 0..sites.len() {
                if remove[k] {
                    touched.push(sites[k]);
                } else if split_it[k] {
                    touched.extend_from_slice(&outs[k].points[..outs[k].len as usize]);
                }
            }
        }
        flatten_into(&outs, &mut next);
        std::mem::swap(&mut sites, &mut next);
        progress.report(iterations as f64 / total_iters as f64)?;
    }
    Ok((sites, iterations, converged))
}
