//! Test fixtures shared by the integration tests.

use decayfab::graph::PatternGraph;
use decayfab::DVec2;
use std::collections::HashMap;

/// Medial graph of the `k × k` grid of `h`-squares at `origin`: a vertex at every grid-edge
/// midpoint, each square contributing the 4-cycle through its edge midpoints.
pub fn grid_medial(k: usize, h: f64, origin: DVec2) -> PatternGraph {
    let mut id: HashMap<(usize, usize, usize, usize), u32> = HashMap::new();
    let (mut pos, mut edges) = (Vec::new(), Vec::new());
    for j in 0..k {
        for i in 0..k {
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let mids: Vec<u32> = (0..4)
                .map(|e| {
                    let (a, b) = (c[e], c[(e + 1) % 4]);
                    let key = (a.0.min(b.0), a.1.min(b.1), a.0.max(b.0), a.1.max(b.1));
                    *id.entry(key).or_insert_with(|| {
                        pos.push(origin + DVec2::new(a.0 as f64 + b.0 as f64, a.1 as f64 + b.1 as f64) * (0.5 * h));
                        pos.len() as u32 - 1
                    })
                })
                .collect();
            for e in 0..4 {
                edges.push([mids[e], mids[(e + 1) % 4]]);
            }
        }
    }
    PatternGraph::from_edges(pos, edges).unwrap()
}
