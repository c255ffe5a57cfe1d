//! Fleury's algorithm with the smallest-turn heuristic: from the current vertex, try the unused
//! ends in order of increasing turn from the arriving edge (exact ties → earlier in rotation)
//! and take the first that is not a bridge of the remaining graph; if every candidate is a
//! bridge take the first (only possible when there is one candidate). The first edge of each
//! circuit is the given start.
//!
//! Bridge test for candidate edge (v, u): with the edge removed, breadth-first searches grow
//! from v and from u in the remaining graph, one vertex expansion each in turn. They stop when
//! one reaches a vertex the other has seen (v, u still connected: not a bridge) or one runs out
//! of vertices (a bridge). The work is at most twice the smaller side's, so tests that cut off
//! a small piece are cheap, and on lattice-like graphs the two searches meet within a few rings.
//! A vertex with a single unused edge needs no test. Worst case is still `O(E)` per step.

use super::walk::Slots;
use crate::error::Result;
use crate::graph::PatternGraph;
use crate::progress::Progress;

struct BridgeTest {
    mark_a: Vec<u32>,
    mark_b: Vec<u32>,
    stamp: u32,
    qa: Vec<u32>,
    qb: Vec<u32>,
}

impl BridgeTest {
    /// True when v and u are disconnected in the graph of unused edges (the candidate edge must
    /// already be marked used).
    fn disconnected(&mut self, graph: &PatternGraph, used: &[bool], v: u32, u: u32) -> bool {
        if self.stamp == u32::MAX {
            self.mark_a.fill(0);
            self.mark_b.fill(0);
            self.stamp = 0;
        }
        self.stamp += 1;
        let st = self.stamp;
        self.qa.clear();
        self.qb.clear();
        self.qa.push(v);
        self.qb.push(u);
        self.mark_a[v as usize] = st;
        self.mark_b[u as usize] = st;
        let (mut ha, mut hb) = (0usize, 0usize);
        loop {
            for side in 0..2 {
                let (q, h, mine, theirs) = if side == 0 {
                    (&mut self.qa, &mut ha, &mut self.mark_a, &self.mark_b)
                } else {
                    (&mut self.qb, &mut hb, &mut self.mark_b, &self.mark_a)
                };
                if *h == q.len() {
                    return true;
                }
                let x = q[*h];
                *h += 1;
                for &end in graph.ends(x) {
                    if used[end.edge as usize] {
                        continue;
                    }
                    let w = graph.opposite_vertex(end);
                    if theirs[w as usize] == st {
                        return false;
                    }
                    if mine[w as usize] != st {
                        mine[w as usize] = st;
                        q.push(w);
                    }
                }
            }
        }
    }
}

/// One circuit per start slot, each as its leaving slots.
pub(super) fn fleury(graph: &PatternGraph, slots: &Slots, starts: &[u32], progress: &mut Progress) -> Result<Vec<Vec<u32>>> {
    let m = graph.edge_count();
    let n = graph.vertex_count();
    let mut used = vec![false; m];
    let mut bt = BridgeTest { mark_a: vec![0; n], mark_b: vec![0; n], stamp: 0, qa: Vec::new(), qb: Vec::new() };
    let mut done = 0usize;
    let mut circuits = Vec::with_capacity(starts.len());
    let mut cands: Vec<(f64, u32)> = Vec::new();
    for &start in starts {
        let mut circuit = vec![start];
        used[graph.rotation[start as usize].edge as usize] = true;
        let mut arrive = slots.far(start);
        loop {
            done += 1;
            if done % 4096 == 0 {
                progress.report(done as f64 / m as f64)?;
            }
            let v = slots.vertex(arrive);
            cands.clear();
            for s in graph.rotation_offsets[v as usize]..graph.rotation_offsets[v as usize + 1] {
                if !used[graph.rotation[s as usize].edge as usize] {
                    cands.push((slots.turn(arrive, s), s));
                }
            }
            if cands.is_empty() {
                break;
            }
            // Stable sort: exact ties keep rotation order.
            cands.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut pick = cands[0].1;
            if cands.len() > 1 {
                for &(_, s) in cands.iter() {
                    let e = graph.rotation[s as usize].edge as usize;
                    used[e] = true;
                    let bridge = bt.disconnected(graph, &used, v, graph.opposite_vertex(graph.rotation[s as usize]));
                    used[e] = false;
                    if !bridge {
                        pick = s;
                        break;
                    }
                }
            }
            used[graph.rotation[pick as usize].edge as usize] = true;
            circuit.push(pick);
            arrive = slots.far(pick);
        }
        circuits.push(circuit);
    }
    Ok(circuits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// Cycle s-a-w-b-c-s with a triangle w-x-y hanging off w.
    fn kite() -> PatternGraph {
        let p = vec![
            DVec2::new(0.0, 0.0),  // s
            DVec2::new(1.0, -1.0), // a
            DVec2::new(2.0, 0.0),  // w
            DVec2::new(1.0, 1.0),  // b
            DVec2::new(0.0, 1.0),  // c
            DVec2::new(3.0, 1.0),  // x
            DVec2::new(3.0, -1.0), // y
        ];
        PatternGraph::from_edges(p, vec![[0, 1], [1, 2], [2, 3], [3, 4], [4, 0], [2, 5], [5, 6], [6, 2]]).unwrap()
    }

    #[test]
    fn bridge_test_finds_bridges_of_the_remaining_graph() {
        let g = kite();
        let mut bt = BridgeTest { mark_a: vec![0; 7], mark_b: vec![0; 7], stamp: 0, qa: Vec::new(), qb: Vec::new() };
        let mut used = vec![false; 8];
        used[2] = true; // candidate w-b removed: b still reaches w through c, s, a.
        assert!(!bt.disconnected(&g, &used, 2, 3));
        used[0] = true; // s-a walked: now w-b cuts b, c, s off.
        assert!(bt.disconnected(&g, &used, 2, 3));
        used[2] = false;
        used[5] = true; // candidate w-x with the triangle intact is not a bridge.
        assert!(!bt.disconnected(&g, &used, 2, 5));
    }

    #[test]
    fn fleury_enters_the_triangle_before_the_bridge() {
        let g = kite();
        let slots = Slots::new(&g);
        let start = slots.slot_of(crate::graph::EdgeEnd { edge: 0, end: 0 });
        let c = fleury(&g, &slots, &[start], &mut Progress::none()).unwrap();
        let verts: Vec<u32> = c[0].iter().map(|&s| slots.vertex(s)).collect();
        assert_eq!(verts.len(), 8);
        // s a w, then the triangle (x, y or y, x) before b c.
        assert_eq!(&verts[..3], &[0, 1, 2]);
        assert_eq!(&verts[6..], &[3, 4]);
    }
}
