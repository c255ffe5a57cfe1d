//! Shared machinery: edge-end slots, transition systems (pairings), reading a pairing into
//! circuits, component order, the lower bound and the metrics of a finished walk.
//!
//! A *slot* is an index into `graph.rotation` (`2·#E` of them): one edge end at its vertex.
//! A walk is stored as the sequence of slots it leaves from. A pairing is `partner[slot]`, the
//! slot at the same vertex paired with it.

use super::{DirectedEdge, Tour, TourMetrics};
use crate::error::{Error, Result};
use crate::graph::{EdgeEnd, PatternGraph};

/// Slot lookup tables.
pub(crate) struct Slots {
    /// `2·#E`: slot of edge end (e, end) at index `2e + end`.
    end_slot: Vec<u32>,
    /// `2·#E`: vertex of each slot.
    vertex: Vec<u32>,
    /// `2·#E`: the slot at the far end of each slot's edge.
    far: Vec<u32>,
    /// `2·#E`: unit direction leaving each slot's vertex along its edge.
    dir: Vec<glam::DVec2>,
}

impl Slots {
    pub(crate) fn new(graph: &PatternGraph) -> Slots {
        use rayon::prelude::*;
        // Gathered per edge end from its vertex's rotation (degree ≤ MAX_DEGREE, so a short
        // scan) rather than scattered: parallel, and the same table as the scatter in slot
        // order would give (last listing wins, 0 if not listed).
        let end_slot: Vec<u32> = (0..graph.rotation.len())
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| {
                let x = EdgeEnd { edge: (i / 2) as u32, end: (i % 2) as u8 };
                let v = graph.edges[i / 2][i % 2] as usize;
                let (lo, hi) = (graph.rotation_offsets[v] as usize, graph.rotation_offsets[v + 1] as usize);
                graph.rotation[lo..hi].iter().rposition(|&y| y == x).map_or(0, |k| (lo + k) as u32)
            })
            .collect();
        let vertex: Vec<u32> = graph.rotation.par_iter().with_min_len(4096).map(|&x| graph.vertex_at(x)).collect();
        let far = graph.rotation.par_iter().with_min_len(4096).map(|x| end_slot[2 * x.edge as usize + 1 - x.end as usize]).collect();
        let dir = graph.rotation.par_iter().with_min_len(4096).map(|&x| graph.end_direction(x)).collect();
        Slots { end_slot, vertex, far, dir }
    }
    /// Slot of an edge end.
    pub(crate) fn slot_of(&self, x: EdgeEnd) -> u32 {
        self.end_slot[2 * x.edge as usize + x.end as usize]
    }
    /// Slot at the far end of `s`'s edge (where a walk leaving along `s` arrives).
    pub(crate) fn far(&self, s: u32) -> u32 {
        self.far[s as usize]
    }
    /// Vertex of slot `s`.
    pub(crate) fn vertex(&self, s: u32) -> u32 {
        self.vertex[s as usize]
    }
    /// Turn (degrees) between two slots at one vertex: arriving along `a`, leaving along `b`;
    /// the same value as [`PatternGraph::turn_deg`].
    #[inline]
    pub(crate) fn turn(&self, a: u32, b: u32) -> f64 {
        let incoming = -self.dir[a as usize];
        let outgoing = self.dir[b as usize];
        incoming.perp_dot(outgoing).atan2(incoming.dot(outgoing)).abs().to_degrees()
    }
    /// `succ[s]`: the slot a walk leaves from after leaving along `s`, under `partner`.
    pub(crate) fn successors(&self, partner: &[u32]) -> Vec<u32> {
        use rayon::prelude::*;
        self.far.par_iter().with_min_len(4096).map(|&f| partner[f as usize]).collect()
    }
}

/// A transition system at one vertex: pairs of indices into its rotation.
pub(crate) type Pairing = [(u8, u8)];

/// Calls `f` with every perfect pairing of `0..d` (d even, ≥ 2), as `d/2` index pairs `(i, j)`,
/// `i < j`, in lexicographic order: the first free index is paired with each later free one.
/// For d = 4: (0,1)(2,3), (0,2)(1,3), (0,3)(1,2).
pub(crate) fn for_each_pairing(d: usize, f: &mut dyn FnMut(&Pairing)) {
    fn rec(free: &mut Vec<u8>, acc: &mut Vec<(u8, u8)>, f: &mut dyn FnMut(&Pairing)) {
        if free.is_empty() {
            f(acc);
            return;
        }
        let i = free.remove(0);
        for k in 0..free.len() {
            let j = free.remove(k);
            acc.push((i, j));
            rec(free, acc, f);
            acc.pop();
            free.insert(k, j);
        }
        free.insert(0, i);
    }
    let mut free: Vec<u8> = (0..d as u8).collect();
    rec(&mut free, &mut Vec::with_capacity(d / 2), f);
}

/// True when chords (a, b) and (c, d) of positions around one vertex cross (interleave).
pub(crate) fn chords_cross(a: u8, b: u8, c: u8, d: u8) -> bool {
    let (a, b) = (a.min(b), a.max(b));
    let (c, d) = (c.min(d), c.max(d));
    (a < c && c < b && b < d) || (c < a && a < d && d < b)
}

/// True when no two of the pairs cross.
pub(crate) fn non_crossing(pairs: &[(u8, u8)]) -> bool {
    (0..pairs.len()).all(|i| (i + 1..pairs.len()).all(|j| !chords_cross(pairs[i].0, pairs[i].1, pairs[j].0, pairs[j].1)))
}

/// Cheapest pairing at `v` among those `allowed` (ties → first in [`for_each_pairing`] order,
/// except that at a 4-valent vertex the straight pairing wins exact ties when allowed).
/// Writes it into `partner` and returns its cost, or None if no pairing is allowed.
pub(crate) fn cheapest_pairing(
    graph: &PatternGraph,
    slots: &Slots,
    v: u32,
    allowed: &dyn Fn(&Pairing) -> bool,
    partner: &mut [u32],
) -> Option<f64> {
    let base = graph.rotation_offsets[v as usize];
    let d = graph.degree(v);
    if d == 0 {
        return Some(0.0);
    }
    if d <= 4 {
        let (k, c) = cheapest_small(slots, base, d, allowed)?;
        for &(i, j) in small_pairing(d, k) {
            partner[(base + i as u32) as usize] = base + j as u32;
            partner[(base + j as u32) as usize] = base + i as u32;
        }
        return Some(c);
    }
    let mut best: Option<(f64, Vec<(u8, u8)>)> = None;
    let mut consider = |pairs: &[(u8, u8)]| {
        if !allowed(pairs) {
            return;
        }
        let c: f64 = pairs.iter().map(|&(i, j)| slots.turn(base + i as u32, base + j as u32)).sum();
        if best.as_ref().is_none_or(|(b, _)| c < *b) {
            best = Some((c, pairs.to_vec()));
        }
    };
    for_each_pairing(d, &mut consider);
    let (c, pairs) = best?;
    for (i, j) in pairs {
        partner[(base + i as u32) as usize] = base + j as u32;
        partner[(base + j as u32) as usize] = base + i as u32;
    }
    Some(c)
}

/// The pairings of degree 2 and 4 in [`cheapest_pairing`]'s order of preference.
const PAIRINGS_2: [[(u8, u8); 2]; 1] = [[(0, 1), (0, 1)]];
const PAIRINGS_4: [[(u8, u8); 2]; 3] = [[(0, 2), (1, 3)], [(0, 1), (2, 3)], [(0, 3), (1, 2)]];

/// Pairing `k` of a vertex of degree `d` ∈ {2, 4}.
pub(crate) fn small_pairing(d: usize, k: u8) -> &'static [(u8, u8)] {
    if d == 2 {
        &PAIRINGS_2[0][..1]
    } else {
        &PAIRINGS_4[k as usize]
    }
}

/// Index of the slot pair (i, j), i < j < 4, of one vertex in a [`PairTurns`] entry.
pub(crate) fn pair_index(i: u8, j: u8) -> usize {
    match (i, j) {
        (0, 1) => 0,
        (0, 2) => 1,
        (0, 3) => 2,
        (1, 2) => 3,
        (1, 3) => 4,
        _ => 5,
    }
}

/// Cost of pairing `k` of a 4-valent vertex from its turns: the same sum, in the same order, as
/// summing [`Slots::turn`] over [`small_pairing`]`(4, k)`.
pub(crate) fn pairing_cost(turns: &[f64; 6], k: u8) -> f64 {
    small_pairing(4, k).iter().map(|&(i, j)| turns[pair_index(i, j)]).sum::<f64>()
}

/// Per vertex (`#V`), the turns [`Slots::turn`]`(base + i, base + j)` between its slots i < j,
/// at [`pair_index`]`(i, j)`, for vertices of degree 2 or 4 (other entries unused).
pub(crate) struct PairTurns(pub(crate) Vec<[f64; 6]>);

/// Index and cost of the cheapest allowed pairing at a vertex of degree 2 or 4 whose first slot
/// is `base`; the straight pairing wins exact ties.
pub(crate) fn cheapest_small(slots: &Slots, base: u32, d: usize, allowed: &dyn Fn(&Pairing) -> bool) -> Option<(u8, f64)> {
    let mut best: Option<(u8, f64)> = None;
    let n = if d == 2 { 1 } else { 3 };
    for k in 0..n as u8 {
        let pairs = small_pairing(d, k);
        if !allowed(pairs) {
            continue;
        }
        let c: f64 = pairs.iter().map(|&(i, j)| slots.turn(base + i as u32, base + j as u32)).sum();
        if best.is_none_or(|(_, b)| c < b) {
            best = Some((k, c));
        }
    }
    best
}

/// Lower bound: Σ over vertices of the cheapest pairing's summed turns (per-vertex costs in
/// parallel, summed in vertex order).
pub(crate) fn lower_bound_total(graph: &PatternGraph, slots: &Slots) -> f64 {
    use rayon::prelude::*;
    let costs: Vec<f64> = (0..graph.vertex_count() as u32)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| {
            let d = graph.degree(v);
            if d <= 4 {
                if d == 0 {
                    0.0
                } else {
                    cheapest_small(slots, graph.rotation_offsets[v as usize], d, &|_| true).map_or(0.0, |x| x.1)
                }
            } else {
                let mut scratch = vec![0u32; graph.rotation.len()];
                cheapest_pairing(graph, slots, v, &|_| true, &mut scratch).unwrap_or(0.0)
            }
        })
        .collect();
    costs.iter().sum()
}

/// Vertex of positive degree nearest the bounding-box minimum corner of such vertices
/// (ties → lower id). The graph must have an edge.
pub(crate) fn default_start_vertex(graph: &PatternGraph) -> u32 {
    let active = || (0..graph.vertex_count() as u32).filter(|&v| graph.degree(v) > 0);
    let min = active().map(|v| graph.positions[v as usize]).fold(glam::DVec2::splat(f64::INFINITY), |a, b| a.min(b));
    nearest(graph, active(), min).expect("graph has an edge")
}

fn nearest(graph: &PatternGraph, candidates: impl Iterator<Item = u32>, p: glam::DVec2) -> Option<u32> {
    let mut best: Option<(f64, u32)> = None;
    for v in candidates {
        let d = graph.positions[v as usize].distance_squared(p);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, v));
        }
    }
    best.map(|(_, v)| v)
}

/// Component count and one start slot per component, in print order: the first is `first`;
/// each next is the first rotation slot of the vertex, in an unvisited component, nearest the
/// previous start (where the previous circuit closes); ties → lower vertex id. `O(C·V)`.
pub(crate) fn component_starts(graph: &PatternGraph, slots: &Slots, first: u32) -> (usize, Vec<u32>) {
    let n = graph.vertex_count();
    // Component ids by first vertex in index order.
    let roots = graph.component_roots();
    let mut comp = vec![u32::MAX; n];
    let mut id_of_root = vec![u32::MAX; n];
    let mut count = 0u32;
    for v in 0..n {
        if graph.degree(v as u32) == 0 {
            continue;
        }
        let r = roots[v] as usize;
        if id_of_root[r] == u32::MAX {
            id_of_root[r] = count;
            count += 1;
        }
        comp[v] = id_of_root[r];
    }
    let mut done = vec![false; count as usize];
    let mut starts = vec![first];
    let mut at = slots.vertex(first);
    done[comp[at as usize] as usize] = true;
    while starts.len() < count as usize {
        let cand = (0..n as u32).filter(|&v| graph.degree(v) > 0 && !done[comp[v as usize] as usize]);
        let v = nearest(graph, cand, graph.positions[at as usize]).expect("an unvisited component remains");
        done[comp[v as usize] as usize] = true;
        starts.push(graph.rotation_offsets[v as usize]);
        at = v;
    }
    (count as usize, starts)
}

/// Checks the circuits (every edge once, closed, consecutive steps share their vertex), builds
/// the [`Tour`] and measures it.
/// `lower_bound`: the lower bound's total if the caller has it (else it is computed here).
/// `pairing`: the transition system the circuits were read from and the turns at vertices of
/// degree 2 and 4, if the caller has them (`2·#E` partner slots; else the pairing is rebuilt
/// from the circuits and the turns measured).
pub(crate) fn assemble(
    graph: &PatternGraph,
    slots: &Slots,
    circuits: &[Vec<u32>],
    lower_bound: Option<f64>,
    pairing: Option<(&[u32], &PairTurns)>,
) -> Result<Tour> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    let m = graph.edge_count();
    // The checks in parallel: as many steps as edges, every edge seen (so none twice), every
    // step continuing from where the previous one arrived. If any fails, the sequential pass
    // below finds and reports the first failure.
    let total: usize = circuits.iter().map(Vec::len).sum();
    let valid = pairing.is_some() && total == m && {
        // Plain stores (no read-modify-write); with `total == m`, all seen means each once.
        let seen: Vec<AtomicBool> = (0..m).into_par_iter().with_min_len(4096).map(|_| AtomicBool::new(false)).collect();
        circuits.iter().all(|c| {
            c.par_iter().with_min_len(4096).enumerate().all(|(i, &s)| {
                seen[graph.rotation[s as usize].edge as usize].store(true, Ordering::Relaxed);
                slots.vertex(slots.far(s)) == slots.vertex(c[(i + 1) % c.len()])
            })
        }) && seen.par_iter().with_min_len(4096).all(|x| x.load(Ordering::Relaxed))
    };
    let (steps, vertices, offsets, rebuilt) = match pairing {
        Some(_) if valid => {
            let mut steps = Vec::with_capacity(m);
            let mut vertices = Vec::with_capacity(m);
            let mut offsets = vec![0u32];
            for c in circuits {
                steps.par_extend(c.par_iter().with_min_len(4096).map(|&s| {
                    let x = graph.rotation[s as usize];
                    DirectedEdge { edge: x.edge, forward: x.end == 0 }
                }));
                vertices.par_extend(c.par_iter().with_min_len(4096).map(|&s| slots.vertex(s)));
                offsets.push(steps.len() as u32);
            }
            (steps, vertices, offsets, Vec::new())
        }
        _ => sequential_walk(graph, slots, circuits)?,
    };
    let (partner, turns) = match pairing {
        Some((p, t)) if valid => (p, Some(t)),
        _ => (&rebuilt[..], None),
    };
    let mut jump_length = 0.0;
    for c in 1..circuits.len() {
        let prev = slots.vertex(circuits[c - 1][0]);
        jump_length += graph.positions[prev as usize].distance(graph.positions[slots.vertex(circuits[c][0]) as usize]);
    }
    let (mut total, mut max) = (0.0f64, 0.0f64);
    let mut crossings = 0usize;
    // Per vertex (in parallel, combined in vertex order): summed and largest turn, crossings.
    let per_vertex: Vec<(f64, f64, usize)> = (0..graph.vertex_count() as u32)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| {
            let base = graph.rotation_offsets[v as usize];
            let mut pairs = [(0u8, 0u8); super::MAX_DEGREE / 2];
            let mut np = 0;
            let (mut sum, mut mx) = (0.0f64, 0.0f64);
            let d = graph.degree(v);
            let cached = turns.filter(|_| d <= 4).map(|t| &t.0[v as usize]);
            for s in base..base + d as u32 {
                let p = partner[s as usize];
                if p > s {
                    let (i, j) = ((s - base) as u8, (p - base) as u8);
                    pairs[np] = (i, j);
                    np += 1;
                    let t = cached.map_or_else(|| slots.turn(s, p), |t| t[pair_index(i, j)]);
                    sum += t;
                    mx = mx.max(t);
                }
            }
            let mut crossings = 0;
            for i in 0..np {
                for j in i + 1..np {
                    crossings += chords_cross(pairs[i].0, pairs[i].1, pairs[j].0, pairs[j].1) as usize;
                }
            }
            (sum, mx, crossings)
        })
        .collect();
    for &(s, m, c) in &per_vertex {
        total += s;
        max = max.max(m);
        crossings += c;
    }
    let lb_total = lower_bound.unwrap_or_else(|| lower_bound_total(graph, slots));
    let per = |x: f64| if m == 0 { 0.0 } else { x / m as f64 };
    let metrics = TourMetrics {
        average_turn_deg: per(total),
        max_turn_deg: max,
        total_turn_deg: total,
        lower_bound_deg: per(lb_total),
        lower_bound_total_deg: lb_total,
        // LB is a lower bound: a negative gap is summation rounding (~1e-14°), not a real one.
        gap_deg: (per(total) - per(lb_total)).max(0.0),
        self_crossings: crossings,
        jumps: circuits.len().saturating_sub(1),
        components: circuits.len(),
        length_mm: graph.edges.iter().map(|&[a, b]| graph.positions[a as usize].distance(graph.positions[b as usize])).sum(),
        jump_length_mm: jump_length,
        edges: m,
        transitions: steps.len(),
    };
    Ok(Tour { steps, vertices, circuit_offsets: offsets, metrics })
}

/// The circuits' steps, vertices, offsets and the pairing they use, checked step by step in
/// order; the first failure is the error.
#[allow(clippy::type_complexity)]
fn sequential_walk(
    graph: &PatternGraph,
    slots: &Slots,
    circuits: &[Vec<u32>],
) -> Result<(Vec<DirectedEdge>, Vec<u32>, Vec<u32>, Vec<u32>)> {
    let m = graph.edge_count();
    let mut used = vec![false; m];
    let mut partner = vec![u32::MAX; graph.rotation.len()];
    let mut steps = Vec::with_capacity(m);
    let mut vertices = Vec::with_capacity(m);
    let mut offsets = vec![0u32];
    for circuit in circuits {
        for (i, &s) in circuit.iter().enumerate() {
            let x = graph.rotation[s as usize];
            if std::mem::replace(&mut used[x.edge as usize], true) {
                return Err(Error::Internal(format!("tour: edge {} traversed twice", x.edge)));
            }
            steps.push(DirectedEdge { edge: x.edge, forward: x.end == 0 });
            vertices.push(slots.vertex(s));
            let arrive = slots.far(s);
            let next = circuit[(i + 1) % circuit.len()];
            if slots.vertex(arrive) != slots.vertex(next) {
                return Err(Error::Internal(format!("tour: step {} does not continue from vertex {}", i + 1, slots.vertex(arrive))));
            }
            partner[arrive as usize] = next;
            partner[next as usize] = arrive;
        }
        offsets.push(steps.len() as u32);
    }
    if let Some(e) = used.iter().position(|&u| !u) {
        return Err(Error::Internal(format!("tour: edge {e} never traversed")));
    }
    Ok((steps, vertices, offsets, partner))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairings_are_enumerated_once_each() {
        for (d, n) in [(2usize, 1usize), (4, 3), (6, 15), (8, 105), (12, 10395)] {
            let mut seen = std::collections::HashSet::new();
            for_each_pairing(d, &mut |p| {
                assert_eq!(p.len(), d / 2);
                let mut v: Vec<(u8, u8)> = p.to_vec();
                v.sort();
                assert!(seen.insert(v));
            });
            assert_eq!(seen.len(), n, "degree {d}");
        }
        let mut nc = 0;
        for_each_pairing(6, &mut |p| nc += non_crossing(p) as usize);
        assert_eq!(nc, 5, "Catalan(3) non-crossing pairings of 6 ends");
    }

    #[test]
    fn chord_crossing() {
        assert!(chords_cross(0, 2, 1, 3));
        assert!(chords_cross(3, 1, 2, 0));
        assert!(!chords_cross(0, 1, 2, 3));
        assert!(!chords_cross(0, 3, 1, 2));
    }
}
