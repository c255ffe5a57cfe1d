//! Reading the cycles of a successor permutation `succ` (see [`Slots::successors`]) in
//! parallel: curve labels for the switching rounds and the final circuits.
//!
//! A walk along `succ` is one dependent memory load per step, so a single walk is bound by
//! memory latency. Every [`MARK`]-th slot is a *marker*; the walks from the markers to the next
//! marker on their cycle (the *segments*) are independent, so they run in parallel chunks, and
//! inside a chunk [`LANES`] of them advance in lockstep to keep several loads in flight. The
//! segments are then linked into cycles through the (small) marker table. The results do not
//! depend on the thread count: every segment is a fixed function of `succ`.

use super::walk::Slots;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// Marker spacing in slot indices.
const MARK: u32 = 64;
/// Segments walked in lockstep per task.
const LANES: usize = 8;
/// Markers per parallel task.
const CHUNK: usize = 256;

fn is_marker(s: u32) -> bool {
    s % MARK == 0
}

/// For every marker k (slot `k·MARK`), follows `succ` until the next marker slot and returns
/// (that marker's index, segment length in slots including marker k). Calls `visit(k, s)` for
/// every slot `s` of segment k (marker first).
fn marker_segments(succ: &[u32], visit: impl Fn(u32, u32) + Sync) -> Vec<(u32, u32)> {
    let markers = succ.len().div_ceil(MARK as usize);
    let mut out = vec![(0u32, 0u32); markers];
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, out)| {
        let first = (c * CHUNK) as u32;
        let mut lane = [(u32::MAX, 0u32, 0u32); LANES]; // (local segment, current slot, length)
        let mut next = 0usize;
        let mut active = 0usize;
        let count = out.len();
        let load = |l: &mut (u32, u32, u32), next: &mut usize| -> bool {
            if *next == count {
                return false;
            }
            let k = first + *next as u32;
            *l = (*next as u32, k * MARK, 1);
            visit(k, k * MARK);
            *next += 1;
            true
        };
        for l in lane.iter_mut() {
            active += load(l, &mut next) as usize;
        }
        while active > 0 {
            for l in lane.iter_mut() {
                if l.0 == u32::MAX {
                    continue;
                }
                let s = succ[l.1 as usize];
                if is_marker(s) {
                    out[l.0 as usize] = (s / MARK, l.2);
                    if !load(l, &mut next) {
                        l.0 = u32::MAX;
                        active -= 1;
                    }
                } else {
                    visit(first + l.0, s);
                    l.1 = s;
                    l.2 += 1;
                }
            }
        }
    });
    out
}

/// Closed curves of a transition system: each is a pair of `succ` cycles, one per direction of
/// travel (the cycle through slot s and the one through the far slot of s's edge).
pub(crate) struct CurveLabels {
    /// `2·#E`: segment of each slot.
    segment: Vec<u32>,
    /// Curve id of each segment.
    curve_of_segment: Vec<u32>,
    /// Number of curves.
    pub(crate) count: usize,
}

impl CurveLabels {
    /// Curve through slot `s` (ids `0..count`).
    #[inline]
    pub(crate) fn curve(&self, s: u32) -> u32 {
        self.curve_of_segment[self.segment[s as usize] as usize]
    }
}

/// Labels every slot with the closed curve of `succ` through it (the same curve for both ends
/// of an edge). Curve ids are numbered in order of their lowest segment; callers only rely on
/// which slots share a curve. `O(E)`.
pub(crate) fn label_curves(slots: &Slots, succ: &[u32]) -> CurveLabels {
    let n = succ.len();
    let seg: Vec<AtomicU32> = (0..n).into_par_iter().with_min_len(4096).map(|_| AtomicU32::new(u32::MAX)).collect();
    // Each slot lies on exactly one segment, so the stores never race.
    let mut next: Vec<u32> = marker_segments(succ, |k, s| seg[s as usize].store(k, Ordering::Relaxed)).into_iter().map(|x| x.0).collect();
    let mut segment: Vec<u32> = seg.into_iter().map(AtomicU32::into_inner).collect();
    // Start slot of each segment; cycles without a marker (short ones) become one segment each,
    // walked here in slot order.
    let mut start: Vec<u32> = (0..next.len() as u32).map(|k| k * MARK).collect();
    for s0 in 0..n as u32 {
        if segment[s0 as usize] != u32::MAX {
            continue;
        }
        let k = next.len() as u32;
        next.push(k);
        start.push(s0);
        let mut s = s0;
        while segment[s as usize] == u32::MAX {
            segment[s as usize] = k;
            s = succ[s as usize];
        }
    }
    // Cycles: follow the segment links, numbering cycles by their lowest segment.
    let mut cycle = vec![u32::MAX; next.len()];
    let mut reps = Vec::new();
    for k in 0..next.len() {
        if cycle[k] != u32::MAX {
            continue;
        }
        let c = reps.len() as u32;
        reps.push(start[k]);
        let mut j = k;
        while cycle[j] == u32::MAX {
            cycle[j] = c;
            j = next[j] as usize;
        }
    }
    drop(next);
    // Curves: a cycle and its reverse (through the far slot of any of its slots) share an id.
    let mut curve_of_cycle = vec![u32::MAX; reps.len()];
    let mut count = 0u32;
    for c in 0..reps.len() {
        if curve_of_cycle[c] != u32::MAX {
            continue;
        }
        let rev = cycle[segment[slots.far(reps[c]) as usize] as usize] as usize;
        curve_of_cycle[c] = count;
        curve_of_cycle[rev] = count;
        count += 1;
    }
    let curve_of_segment = cycle.iter().map(|&c| curve_of_cycle[c as usize]).collect();
    CurveLabels { segment, curve_of_segment, count: count as usize }
}

/// Follows `succ` from leaving slot `start` until it returns: one closed circuit, as its leaving
/// slots. Stops after `max_len + 1` slots if the cycle is longer (a broken `succ`). `O(length)`.
fn read_sequential(succ: &[u32], start: u32, max_len: usize) -> Vec<u32> {
    let mut out = Vec::new();
    let mut s = start;
    loop {
        out.push(s);
        s = succ[s as usize];
        if s == start || out.len() > max_len {
            return out;
        }
    }
}

/// One closed circuit per start slot: the `succ` cycle from that slot, as its leaving slots (as
/// [`read_sequential`] gives them, in parallel for long cycles). `max_len`: the edge count; a
/// longer cycle is cut after `max_len + 1` slots.
pub(crate) fn read_circuits(succ: &[u32], starts: &[u32], max_len: usize) -> Vec<Vec<u32>> {
    let mut links: Option<Vec<(u32, u32)>> = None;
    let mut circuits = Vec::with_capacity(starts.len());
    for &start in starts {
        // The prefix up to the first marker, read here.
        let mut prefix = Vec::new();
        let mut s = start;
        loop {
            prefix.push(s);
            s = succ[s as usize];
            if s == start || is_marker(s) || prefix.len() > max_len {
                break;
            }
        }
        if s == start || prefix.len() > max_len {
            circuits.push(prefix);
            continue;
        }
        let links = links.get_or_insert_with(|| marker_segments(succ, |_, _| {}));
        // Segments from the first marker on; the last one (whose link returns to the first
        // marker) holds the prefix at its end, so it is cut short by the prefix length.
        let first = s / MARK;
        let mut segs: Vec<(u32, u32)> = Vec::new(); // (start slot, length)
        let mut total = prefix.len();
        let mut k = first;
        let mut too_long = false;
        loop {
            let (nk, len) = links[k as usize];
            let len = if nk == first { len as usize - prefix.len() } else { len as usize };
            segs.push((k * MARK, len as u32));
            total += len;
            if total > max_len {
                too_long = true;
                break;
            }
            if nk == first {
                break;
            }
            k = nk;
        }
        if too_long {
            circuits.push(read_sequential(succ, start, max_len));
            continue;
        }
        let mut out = vec![0u32; total];
        let (head, mut rest) = out.split_at_mut(prefix.len());
        head.copy_from_slice(&prefix);
        // Tasks of CHUNK segments, each with its own part of the output.
        let mut tasks = Vec::with_capacity(segs.len().div_ceil(CHUNK));
        for group in segs.chunks(CHUNK) {
            let len: usize = group.iter().map(|x| x.1 as usize).sum();
            let (part, tail) = rest.split_at_mut(len);
            rest = tail;
            tasks.push((group, part));
        }
        tasks.into_par_iter().for_each(|(group, part)| {
            // Lanes: (next slot, write position, end position).
            let mut lane = [(0u32, 0usize, 0usize); LANES];
            let mut next = 0usize;
            let mut at = 0usize;
            let mut active = 0usize;
            // A segment may be empty (when the start slot is itself a marker), so skip those.
            let load = |l: &mut (u32, usize, usize), next: &mut usize, at: &mut usize| -> bool {
                while *next < group.len() {
                    let (s, len) = group[*next];
                    *next += 1;
                    if len > 0 {
                        *l = (s, *at, *at + len as usize);
                        *at += len as usize;
                        return true;
                    }
                }
                false
            };
            for l in lane.iter_mut() {
                active += load(l, &mut next, &mut at) as usize;
            }
            while active > 0 {
                for l in lane.iter_mut() {
                    if l.1 == l.2 {
                        continue;
                    }
                    part[l.1] = l.0;
                    l.0 = succ[l.0 as usize];
                    l.1 += 1;
                    if l.1 == l.2 && !load(l, &mut next, &mut at) {
                        active -= 1;
                    }
                }
            }
        });
        circuits.push(out);
    }
    circuits
}
