//! Merging the closed curves of a transition system into one circuit per component by
//! switching pairings at vertices (Kruskal over curve ids), shared by `StraightMst` and
//! `NoncrossingMst`.
//!
//! Fact used throughout: if pairs (a, b) and (c, d) at a vertex lie on two *different* closed
//! curves, re-pairing them as (a, c)(b, d) or as (a, d)(b, c) joins the two curves into one (cut
//! each curve open at the vertex and reconnect the four loose ends: either way round gives a
//! single loop). Re-pairing two pairs of the *same* curve splits it or keeps it one, so those are
//! never candidates.
//!
//! A round: label the curves (`O(E)`); list, at every vertex, every two pairs on different
//! curves with their cheapest allowed re-pairing and its extra cost Δ = c_new − c_old; sort by
//! (Δ, vertex, slots); accept a candidate when union-find says its two curves are still apart
//! and no accepted candidate of this round touches its four ends. Every accepted switch joins
//! two current curves (the curves are unions of the round's labelled curves, one per
//! union-find class, because every earlier switch of the round was a join at another pair of
//! ends), so the curve count falls by one per switch.
//!
//! At vertices of degree ≤ 4 there is one candidate per vertex, so one round gives a spanning
//! forest of the "curve graph" (curves as nodes, vertices where two curves meet as edges), which
//! is connected within each connected component of the graph: one round finishes. Vertices of
//! degree ≥ 6 may need further rounds (each accepts ≥ 1 switch), so the loop always ends.
//!
//! Complexity: rounds × (`O(E)` + candidates·log); one round on degree-2/4 graphs.
//!
//! # StraightMst
//! `StraightMst`: start from the cheapest pairing at every vertex — at a 4-valent vertex the
//! straight (crossing) one wherever it is cheapest, which is everywhere on lattice-like graphs,
//! and wins exact ties; the forced pair at 2-valent vertices — giving k closed strands. Then
//! [`merge_curves`] with any re-pairing allowed: at a vertex where two different strands cross,
//! the switch goes to the cheaper of the other two pairings (the two smoothings when the start
//! was straight) at cost Δ = c_new − c_old ≥ 0, and Kruskal over strand ids picks the k − 1
//! switches of least total Δ. Finally each component's circuit is read off the transition system
//! from its start slot (`O(E)`).
//!
//! Starting from the cheapest pairing rather than always the straight one can only lower the
//! total turn; on medial graphs of quad meshes the two coincide. Vertices of degree ≥ 6 start
//! from their cheapest pairing too, and switch any two of their pairs (see `switching`).
//!
//! # NoncrossingMst
//! `NoncrossingMst`: a circuit that never crosses itself (an A-trail).
//!
//! Start from the cheaper non-crossing smoothing at every 4-valent vertex ((r0, r1)(r2, r3) or
//! (r1, r2)(r3, r0); exact ties → the first) and the forced pair at 2-valent vertices. The
//! resulting closed loops never cross. Then merge them with Kruskal: at a vertex where two
//! different loops meet, switching to the other smoothing re-pairs the four ends of two distinct
//! loops and so joins them, at cost Δ = c_other − c_cheaper ≥ 0, and the result is still
//! non-crossing. `self_crossings` is therefore 0.
//!
//! ## Why the result is one circuit per component
//! Curves of a transition system and vertices where two of them meet form the *loop graph*. It
//! is connected when the graph is: walking along any path of edges from one loop to another, the
//! loop can only change at a vertex both loops pass through. At a 4-valent vertex the two pairs
//! lie on the two loops that meet there, so every loop-graph edge is one available switch, and
//! each switch is a join as long as its two loops are in different union-find classes (the
//! current curves are exactly the unions of initial loops per class). Kruskal therefore accepts
//! a spanning tree of the loop graph: k − 1 joins, one curve.
//!
//! ## Why it is the cheapest non-crossing circuit (graphs of degree 2 and 4)
//! docs/pipeline.md §7's medial-graph view: colour the faces black and white; at each 4-valent
//! vertex one smoothing connects the two black corners (vertex in A), the other does not; the
//! curve count is 2k(A) + |A| − |V_black| and one circuit ⇔ A is a spanning tree of the black
//! faces' graph. Each switch changes the curve count by ±1, so any single circuit reached from
//! the cheapest smoothing with k − 1 curves to remove differs from it at ≥ k − 1 vertices, and
//! the optimum (an MST on w = c_in − c_out) differs at exactly k − 1 (Kruskal keeps a maximal
//! forest of the negative edges and adds k(A₀) − 1 positive ones). Applied in any order those
//! switches are all joins of distinct curves, i.e. a spanning tree of the loop graph, whose
//! weight is the cost increase; Kruskal finds the lightest such tree. Hence equal cost.
//!
//! Degree ≥ 6: the start is the cheapest non-crossing pairing and switches must leave the
//! vertex non-crossing. Such graphs need not have an A-trail at all; if no non-crossing join is
//! left, a crossing join is used and counted in `self_crossings`.

use super::cycles::{label_curves, read_circuits};
use super::walk::{cheapest_pairing, chords_cross, non_crossing, pair_index, pairing_cost, small_pairing, PairTurns, Slots};
use crate::error::{Error, Result};
use crate::graph::PatternGraph;
use crate::progress::Progress;
use rayon::prelude::*;

/// `StraightMst` (`allowed = Any`) or `NoncrossingMst` (`allowed = NonCrossing`): the cheapest
/// allowed pairing at every vertex, then [`merge_curves`]; one circuit per start slot, each as its
/// leaving slots.
/// Also returns the lower bound (Σ over vertices of the cheapest pairing's turns), which the
/// pairing costs computed here give for free, the final pairing (`partner`, `2·#E` slots) and
/// the turns between the slots of every vertex of degree 2 or 4, for the metrics.
#[allow(clippy::type_complexity)]
pub(super) fn mst_circuits(
    graph: &PatternGraph,
    slots: &Slots,
    starts: &[u32],
    components: usize,
    allowed: Allowed,
    progress: &mut Progress,
) -> Result<(Vec<Vec<u32>>, f64, Vec<u32>, PairTurns)> {
    let mut partner = vec![u32::MAX; graph.rotation.len()];
    let ok = |p: &[(u8, u8)]| allowed == Allowed::Any || non_crossing(p);
    // Per vertex of degree 2 or 4 the turns between its slots ([`PairTurns`]), the allowed
    // choice and the cheapest cost (the lower bound's term). Others one by one below.
    let per: Vec<([f64; 6], u8, f64)> = (0..graph.vertex_count() as u32)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| {
            let d = graph.degree(v);
            let base = graph.rotation_offsets[v as usize];
            match d {
                2 => {
                    let t = slots.turn(base, base + 1);
                    ([t, 0.0, 0.0, 0.0, 0.0, 0.0], 0, t)
                }
                4 => {
                    let mut turns = [0.0; 6];
                    for i in 0..4u8 {
                        for j in i + 1..4 {
                            turns[pair_index(i, j)] = slots.turn(base + i as u32, base + j as u32);
                        }
                    }
                    let c = [0, 1, 2].map(|k| pairing_cost(&turns, k));
                    let mut choice = u8::MAX;
                    for k in 0..3u8 {
                        if ok(small_pairing(4, k)) && (choice == u8::MAX || c[k as usize] < c[choice as usize]) {
                            choice = k;
                        }
                    }
                    let lb = c.iter().copied().fold(f64::INFINITY, f64::min);
                    (turns, choice, lb)
                }
                _ => ([0.0; 6], u8::MAX, f64::NAN),
            }
        })
        .collect();
    let mut lb = 0.0;
    let mut scratch = Vec::new();
    for v in 0..graph.vertex_count() as u32 {
        let d = graph.degree(v);
        let base = graph.rotation_offsets[v as usize];
        let (_, choice, lb_v) = per[v as usize];
        if choice != u8::MAX {
            for &(i, j) in small_pairing(d, choice) {
                partner[(base + i as u32) as usize] = base + j as u32;
                partner[(base + j as u32) as usize] = base + i as u32;
            }
        } else if d > 0 {
            cheapest_pairing(graph, slots, v, &ok, &mut partner);
        }
        lb += if lb_v.is_nan() {
            if d == 0 {
                0.0
            } else {
                scratch.resize(graph.rotation.len(), 0);
                cheapest_pairing(graph, slots, v, &|_| true, &mut scratch).unwrap_or(0.0)
            }
        } else {
            lb_v
        };
    }
    let turns = PairTurns(per.into_iter().map(|x| x.0).collect());
    merge_curves(graph, slots, &mut partner, allowed, components, &turns.0, progress)?;
    let succ = slots.successors(&partner);
    let circuits = read_circuits(&succ, starts, graph.edge_count());
    Ok((circuits, lb, partner, turns))
}

/// Which re-pairings a switch may produce.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Allowed {
    /// Any pairing.
    Any,
    /// Only pairings with no two crossing pairs at the vertex.
    NonCrossing,
}

struct Candidate {
    delta: f64,
    vertex: u32,
    /// New pairs (s[0], s[1]) and (s[2], s[3]).
    s: [u32; 4],
    curves: [u32; 2],
}

/// A key whose unsigned order is `f64::total_cmp`'s.
fn total_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

fn find(p: &mut [u32], mut x: u32) -> u32 {
    while p[x as usize] != x {
        p[x as usize] = p[p[x as usize] as usize];
        x = p[x as usize];
    }
    x
}

/// Switches pairings in `partner` until there is one curve per component. With
/// `Allowed::NonCrossing`, if a round finds no non-crossing join (possible only at degree ≥ 6)
/// it allows crossing joins for that round. Returns the number of switches made.
pub(super) fn merge_curves(
    graph: &PatternGraph,
    slots: &Slots,
    partner: &mut [u32],
    allowed: Allowed,
    components: usize,
    turns4: &[[f64; 6]],
    progress: &mut Progress,
) -> Result<usize> {
    let mut switches = 0usize;
    let mut relax = false;
    let mut touched = vec![false; partner.len()];
    // Curves left after the last round, when that round joined as many as it needed to.
    let mut known: Option<usize> = None;
    loop {
        if known.is_some_and(|k| k <= components) {
            return Ok(switches);
        }
        let succ = slots.successors(partner);
        let labels = label_curves(slots, &succ);
        drop(succ);
        let curves = labels.count;
        if curves <= components {
            return Ok(switches);
        }
        progress.report(0.0)?;
        let curve = |s: u32| labels.curve(s);
        let mode = if relax { Allowed::Any } else { allowed };
        let at_vertex = |v: u32, out: &mut Vec<Candidate>| {
            let (lo, hi) = (graph.rotation_offsets[v as usize], graph.rotation_offsets[v as usize + 1]);
            if hi - lo < 4 {
                return;
            }
            let mut pairs = [(0u32, 0u32); super::MAX_DEGREE / 2];
            let mut np = 0;
            for s in lo..hi {
                if partner[s as usize] > s {
                    pairs[np] = (s, partner[s as usize]);
                    np += 1;
                }
            }
            let pairs = &pairs[..np];
            for i in 0..pairs.len() {
                for j in i + 1..pairs.len() {
                    let ((a, b), (c, d)) = (pairs[i], pairs[j]);
                    let (ca, cc) = (curve(a), curve(c));
                    if ca == cc {
                        continue;
                    }
                    // Cost of a pairing of two pairs: cached per 4-valent vertex (the pairs are
                    // then all of its slots), else measured.
                    let cost = |x: u32, y: u32, z: u32, w: u32| -> f64 {
                        if hi - lo == 4 {
                            let turn = |x: u32, y: u32| {
                                let (i, j) = ((x - lo).min(y - lo), (x - lo).max(y - lo));
                                turns4[v as usize][pair_index(i as u8, j as u8)]
                            };
                            turn(x, y) + turn(z, w)
                        } else {
                            slots.turn(x, y) + slots.turn(z, w)
                        }
                    };
                    let old = cost(a, b, c, d);
                    let mut best: Option<Candidate> = None;
                    for alt in [[a, c, b, d], [a, d, b, c]] {
                        if mode == Allowed::NonCrossing {
                            let p = |s: u32| (s - lo) as u8;
                            let cross = chords_cross(p(alt[0]), p(alt[1]), p(alt[2]), p(alt[3]))
                                || pairs.iter().enumerate().any(|(k, &(x, y))| {
                                    k != i
                                        && k != j
                                        && (chords_cross(p(alt[0]), p(alt[1]), p(x), p(y))
                                            || chords_cross(p(alt[2]), p(alt[3]), p(x), p(y)))
                                });
                            if cross {
                                continue;
                            }
                        }
                        let delta = cost(alt[0], alt[1], alt[2], alt[3]) - old;
                        if best.as_ref().is_none_or(|b| delta < b.delta) {
                            best = Some(Candidate { delta, vertex: v, s: alt, curves: [ca, cc] });
                        }
                    }
                    out.extend(best);
                }
            }
        };
        // 4-valent vertices (one candidate at most) in parallel; the others one by one.
        let mut cands: Vec<Candidate> = (0..graph.vertex_count() as u32)
            .into_par_iter()
            .with_min_len(1024)
            .filter(|&v| graph.degree(v) == 4)
            .filter_map(|v| {
                let mut out = Vec::new();
                at_vertex(v, &mut out);
                out.pop()
            })
            .collect();
        for v in 0..graph.vertex_count() as u32 {
            if graph.degree(v) > 4 {
                at_vertex(v, &mut cands);
            }
        }
        if cands.is_empty() {
            if mode == Allowed::NonCrossing {
                relax = true;
                continue;
            }
            return Err(Error::Internal(format!("tour: {curves} curves for {components} components but no vertex joins two of them")));
        }
        // Order (delta by total_cmp, vertex, s), sorted as compact keys: `total_key` orders as
        // `total_cmp`, and (delta, vertex) only ties at one vertex of degree ≥ 6.
        let mut order: Vec<(u64, u32, u32)> =
            cands.par_iter().enumerate().with_min_len(4096).map(|(i, c)| (total_key(c.delta), c.vertex, i as u32)).collect();
        order.par_sort_unstable_by(|x, y| (x.0, x.1).cmp(&(y.0, y.1)).then_with(|| cands[x.2 as usize].s.cmp(&cands[y.2 as usize].s)));
        let mut uf: Vec<u32> = (0..curves as u32).collect();
        let mut accepted = Vec::new();
        let mut accepted_joins = 0usize;
        for c in order.iter().map(|x| &cands[x.2 as usize]) {
            // One curve per component left: every later candidate joins a curve to itself.
            if curves - accepted_joins <= components {
                break;
            }
            if c.s.iter().any(|&s| touched[s as usize]) {
                continue;
            }
            let (r0, r1) = (find(&mut uf, c.curves[0]), find(&mut uf, c.curves[1]));
            if r0 == r1 {
                continue;
            }
            uf[r0.max(r1) as usize] = r0.min(r1);
            // Non-crossing checks were made against the round's pairing, so at most one
            // non-crossing switch per vertex per round; `Any` switches only need disjoint ends.
            let (lo, hi) = (graph.rotation_offsets[c.vertex as usize], graph.rotation_offsets[c.vertex as usize + 1]);
            let touch: Vec<u32> = if mode == Allowed::NonCrossing { (lo..hi).collect() } else { c.s.to_vec() };
            for &s in &touch {
                touched[s as usize] = true;
            }
            accepted.extend(touch);
            partner[c.s[0] as usize] = c.s[1];
            partner[c.s[1] as usize] = c.s[0];
            partner[c.s[2] as usize] = c.s[3];
            partner[c.s[3] as usize] = c.s[2];
            switches += 1;
            accepted_joins += 1;
        }
        for s in &accepted {
            touched[*s as usize] = false;
        }
        // A relaxed (crossing-allowed) round is only a fallback for the round that needed it.
        relax = false;
        known = Some(curves - accepted_joins);
    }
}
