//! Variable-radius Poisson disk sampling (Bridson 2007 style).
//!
//! Radius r(x) = √(c / n(x)). Two points p, q conflict when |p − q| < (r(p) + r(q)) / 2; the
//! search for conflicts covers 2·r(q), so r may change by up to a factor 3 within 2·r without
//! missed conflicts. Candidates are drawn around a random active point p at a distance uniform in
//! [r(p), 2r(p)], `poisson_attempts` (k) of them before p retires. Growth is seeded from a
//! shuffled, jittered lattice of pitch r_max so every part of the shape wider than about r_max
//! gets points. One point per cell of a background grid of pitch r_min/√2; the grid may hold at
//! most `MAX_GRID_CELLS` cells, which limits the n_max/n_min ratio times the count.
//!
//! Calibration: c is measured, not assumed: [`calibrate`] samples r = 1 on a 60 × 60 square and
//! counts the points in the central 40 × 40 (no boundary effect). For k = 30 this gives
//! c = 0.624 (docs/pipeline.md quotes 0.70 at maximality; Bridson with finite k stops short of maximal).
//! In `Count(N)` mode the sampling is rerun (same seed) with c rescaled by achieved/N until the
//! count is within 0.5% of N (at most 8 runs; the closest run is kept).

use super::domain::Domain;
use super::{CountMode, DitherOptions};
use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::shape::Aabb;
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Most background-grid cells.
pub const MAX_GRID_CELLS: usize = 100_000_000;
const MAX_RUNS: usize = 8;

struct Grid {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    slots: Vec<u32>,
}

impl Grid {
    fn index(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell;
        ((q.x.floor().max(0.0) as usize).min(self.nx - 1), (q.y.floor().max(0.0) as usize).min(self.ny - 1))
    }
}

/// Core sampler on `bbox` with an admissibility test and a radius field.
#[allow(clippy::too_many_arguments)]
fn sample<V, R>(
    bbox: Aabb,
    r_min: f64,
    r_max: f64,
    k: usize,
    seed: u64,
    valid: V,
    radius: R,
    progress: &mut dyn FnMut(usize) -> Result<()>,
) -> Result<Vec<DVec2>>
where
    V: Fn(DVec2) -> bool,
    R: Fn(DVec2) -> f64,
{
    let cell = r_min / std::f64::consts::SQRT_2;
    let size = bbox.size();
    let (nx, ny) = ((size.x / cell).floor() + 1.0, (size.y / cell).floor() + 1.0);
    if !(nx * ny <= MAX_GRID_CELLS as f64) {
        return Err(Error::out_of_range("Poisson disk grid cells (area · n_max)", nx * ny, 1.0, MAX_GRID_CELLS as f64));
    }
    let (nx, ny) = (nx as usize, ny as usize);
    let mut grid = Grid { origin: bbox.min, cell, nx, ny, slots: vec![u32::MAX; nx * ny] };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pts: Vec<DVec2> = Vec::new();
    let mut rad: Vec<f64> = Vec::new();
    let mut active: Vec<u32> = Vec::new();

    let conflict = |grid: &Grid, pts: &[DVec2], rad: &[f64], q: DVec2, rq: f64| -> bool {
        let reach = (2.0 * rq).min(0.5 * (rq + r_max));
        let (i0, j0) = grid.index(q - DVec2::splat(reach));
        let (i1, j1) = grid.index(q + DVec2::splat(reach));
        for j in j0..=j1 {
            for i in i0..=i1 {
                let s = grid.slots[j * grid.nx + i];
                if s != u32::MAX {
                    let d = 0.5 * (rad[s as usize] + rq);
                    if pts[s as usize].distance_squared(q) < d * d {
                        return true;
                    }
                }
            }
        }
        false
    };
    let insert = |grid: &mut Grid, pts: &mut Vec<DVec2>, rad: &mut Vec<f64>, active: &mut Vec<u32>, q: DVec2, rq: f64| {
        let (i, j) = grid.index(q);
        grid.slots[j * grid.nx + i] = pts.len() as u32;
        active.push(pts.len() as u32);
        pts.push(q);
        rad.push(rq);
    };

    // Seeds: a jittered lattice of pitch r_max, visited in a shuffled order.
    let sx = (size.x / r_max).ceil().max(1.0) as usize;
    let sy = (size.y / r_max).ceil().max(1.0) as usize;
    let mut seeds: Vec<DVec2> = Vec::with_capacity(sx * sy);
    for j in 0..sy {
        for i in 0..sx {
            let u = DVec2::new(rng.random::<f64>(), rng.random::<f64>());
            seeds.push(bbox.min + (DVec2::new(i as f64, j as f64) + u) * DVec2::new(size.x / sx as f64, size.y / sy as f64));
        }
    }
    for i in (1..seeds.len()).rev() {
        let j = rng.random_range(0..=i);
        seeds.swap(i, j);
    }
    let mut last_report = 0usize;
    for seed_point in seeds {
        if !valid(seed_point) {
            continue;
        }
        let r0 = radius(seed_point);
        if conflict(&grid, &pts, &rad, seed_point, r0) {
            continue;
        }
        insert(&mut grid, &mut pts, &mut rad, &mut active, seed_point, r0);
        while !active.is_empty() {
            let a = rng.random_range(0..active.len());
            let p = pts[active[a] as usize];
            let rp = rad[active[a] as usize];
            let mut found = false;
            for _ in 0..k {
                let t = rng.random::<f64>() * std::f64::consts::TAU;
                let d = rp * (1.0 + rng.random::<f64>());
                let q = p + DVec2::new(t.cos(), t.sin()) * d;
                if !valid(q) {
                    continue;
                }
                let rq = radius(q);
                if !conflict(&grid, &pts, &rad, q, rq) {
                    insert(&mut grid, &mut pts, &mut rad, &mut active, q, rq);
                    found = true;
                    break;
                }
            }
            if !found {
                active.swap_remove(a);
            }
            if pts.len() >= last_report + 65_536 {
                last_report = pts.len();
                progress(pts.len())?;
                if pts.len() > super::MAX_POINTS {
                    return Err(Error::out_of_range("achieved point count", pts.len() as f64, 0.0, super::MAX_POINTS as f64));
                }
            }
        }
    }
    Ok(pts)
}

/// Measured c = n·r² of this sampler at constant radius with `k` attempts (interior density).
pub fn calibrate(k: usize) -> f64 {
    let side = 60.0;
    let bbox = Aabb { min: DVec2::ZERO, max: DVec2::splat(side) };
    let pts = sample(bbox, 1.0, 1.0, k, 0x5eed, |p| bbox.contains(p), |_| 1.0, &mut |_| Ok(())).unwrap_or_default();
    let inner = pts.iter().filter(|p| p.x >= 10.0 && p.x < 50.0 && p.y >= 10.0 && p.y < 50.0).count();
    inner as f64 / 1600.0
}

pub(crate) fn run(dom: &Domain, o: &DitherOptions, requested: usize, progress: &mut Progress) -> Result<(Vec<DVec2>, usize, bool)> {
    let c = calibrate(o.poisson_attempts);
    let runs = if matches!(o.count, CountMode::Count(_)) { MAX_RUNS } else { 1 };
    let mut scale = 1.0;
    let mut best: Option<Vec<DVec2>> = None;
    let mut iterations = 0;
    for run in 0..runs {
        let ce = c * scale;
        let r_min = (ce / dom.n_max).sqrt();
        let r_max = (ce / dom.n_min).sqrt();
        let mut report = |count: usize| progress.report((run as f64 + (count as f64 / requested as f64).min(1.0)) / runs as f64);
        let pts = sample(dom.bbox, r_min, r_max, o.poisson_attempts, o.seed, |p| dom.valid(p), |p| (ce / dom.n(p)).sqrt(), &mut report)?;
        iterations += 1;
        let err = |v: &Vec<DVec2>| (v.len() as f64 - requested as f64).abs();
        let ratio = pts.len() as f64 / requested as f64;
        if best.as_ref().is_none_or(|b| err(&pts) < err(b)) {
            best = Some(pts);
        }
        if (ratio - 1.0).abs() <= 0.005 || !(ratio > 0.0) {
            break;
        }
        scale *= ratio;
        progress.report((run + 1) as f64 / runs as f64)?;
    }
    Ok((best.unwrap_or_default(), iterations, true))
}
