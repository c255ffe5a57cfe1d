//! Hierholzer's algorithm (the stack form): walk on from the top of the stack while it has an
//! unused edge; when stuck, pop the vertex into the output. The reversed pop order is the
//! circuit, with each sub-circuit spliced in at the vertex it started from.
//!
//! Edge choice at vertex v reached along arriving slot a:
//! - plain: the first unused end in v's rotation order (scan from the rotation start; a
//!   per-vertex cursor makes all scans `O(E)` in total);
//! - smallest turn: the unused end b minimising `turn(a, b)`; exact ties → earlier in rotation.
//!   With no arriving edge (back at the start vertex) the first unused end in rotation order.
//!
//! A spliced sub-circuit starts with the heuristic's choice after `a`, but its last edge is
//! followed by whatever edge the walk had taken from v before: that transition was never chosen.

use super::walk::Slots;
use crate::error::Result;
use crate::graph::PatternGraph;
use crate::progress::Progress;

/// One circuit per start slot, each as its leaving slots.
pub(super) fn hierholzer(
    graph: &PatternGraph,
    slots: &Slots,
    starts: &[u32],
    smallest_turn: bool,
    progress: &mut Progress,
) -> Result<Vec<Vec<u32>>> {
    let m = graph.edge_count();
    let mut used = vec![false; m];
    let mut cursor: Vec<u32> = graph.rotation_offsets[..graph.vertex_count()].to_vec();
    let mut done = 0usize;
    let mut circuits = Vec::with_capacity(starts.len());
    // Stack entries: (vertex, arriving slot or u32::MAX at the bottom).
    let mut stack: Vec<(u32, u32)> = Vec::new();
    for &start in starts {
        let mut rev: Vec<u32> = Vec::new();
        let v0 = slots.vertex(start);
        used[graph.rotation[start as usize].edge as usize] = true;
        let a0 = slots.far(start);
        stack.push((v0, u32::MAX));
        stack.push((slots.vertex(a0), a0));
        while let Some(&(v, arrive)) = stack.last() {
            let (lo, hi) = (graph.rotation_offsets[v as usize], graph.rotation_offsets[v as usize + 1]);
            let pick = if smallest_turn && arrive != u32::MAX {
                let mut best: Option<(f64, u32)> = None;
                for s in lo..hi {
                    if !used[graph.rotation[s as usize].edge as usize] {
                        let t = slots.turn(arrive, s);
                        if best.is_none_or(|(bt, _)| t < bt) {
                            best = Some((t, s));
                        }
                    }
                }
                best.map(|(_, s)| s)
            } else {
                let c = &mut cursor[v as usize];
                while *c < hi && used[graph.rotation[*c as usize].edge as usize] {
                    *c += 1;
                }
                (*c < hi).then_some(*c)
            };
            match pick {
                Some(s) => {
                    used[graph.rotation[s as usize].edge as usize] = true;
                    let a = slots.far(s);
                    stack.push((slots.vertex(a), a));
                }
                None => {
                    stack.pop();
                    if arrive != u32::MAX {
                        rev.push(slots.far(arrive));
                        done += 1;
                        if done % 4096 == 0 {
                            progress.report(done as f64 / m as f64)?;
                        }
                    }
                }
            }
        }
        rev.reverse();
        circuits.push(rev);
    }
    Ok(circuits)
}
