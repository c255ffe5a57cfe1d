//! Stage 7 — the tour (docs/pipeline.md §7): one continuous closed walk over every edge of a
//! [`PatternGraph`], chosen to turn as little as possible.
//!
//! # Transition systems
//! An Euler circuit is fixed by its *transition system*: at every vertex, a pairing of the
//! incident edge ends (the walk arrives along one end of a pair and leaves along the other).
//! At a 4-valent vertex with CCW rotation `[r0, r1, r2, r3]` there are three pairings: the
//! straight one (r0, r2)(r1, r3), where the curve crosses itself, and the two non-crossing
//! smoothings (r0, r1)(r2, r3) and (r1, r2)(r3, r0). A transition system is an Euler circuit
//! exactly when following it traces a single closed curve per component. The cost of a pair is
//! the turning angle [`PatternGraph::turn_deg`] (0° = straight on, 180° = reversal), the same in
//! both directions of travel.
//!
//! # Algorithms ([`TourAlgorithm`])
//! - `Hierholzer`: the classic stack algorithm, taking the first unused edge in rotation order.
//! - `HierholzerSmallestTurn`: the same, taking the unused edge of smallest turn from the edge
//!   the walk arrived by (the paper's heuristic). Splicing of sub-circuits means some output
//!   transitions were never chosen by the heuristic; metrics measure the output.
//! - `FleurySmallestTurn`: walk forward taking the smallest-turn unused edge that is not a bridge
//!   of the remaining graph (unless it is the only one). The bridge test is a bidirectional
//!   breadth-first search from both ends of the candidate that stops as soon as the searches meet
//!   (not a bridge) or one side runs out (bridge), so its cost is bounded by the smaller side.
//!   Inputs above [`TourOptions::fleury_max_edges`] are refused with `OutOfRange`.
//! - `StraightMst` (default): the cheapest pairing everywhere (the straight one at 4-valent
//!   lattice vertices) gives k closed strands; switching a vertex where two different strands
//!   meet to another pairing merges those two strands at cost Δ = c_new − c_old; Kruskal over the
//!   strand ids picks k − 1 switches of least total Δ → one circuit per component.
//! - `NoncrossingMst`: the same with only non-crossing pairings allowed (an A-trail): start from
//!   the cheaper smoothing, switch to the other smoothing. The `switching` module's documentation
//!   shows why the result is one circuit and why it is the cheapest non-crossing circuit.
//!
//! # Disconnected graphs
//! Each component becomes one closed circuit. The first starts at the requested (or default)
//! start; each next one starts at the vertex of an unvisited component nearest to where the
//! previous circuit closed (ties → lower vertex id). `jumps = components − 1`.
//!
//! # Limits
//! Vertex degrees must be even (odd degree → `InvalidArgument` naming the vertex) and at most
//! [`MAX_DEGREE`] (the lower bound enumerates all pairings at a vertex). Cost: `O(E)` for the
//! Hierholzer variants' bookkeeping plus `O(Σ deg²)` turn evaluations; `O(E log E)` for the MST
//! algorithms; reading a transition system into a walk is `O(E)`.
//!
//! Determinism: every choice has a documented tie-break, nothing is randomised, and the
//! parallel steps (per-vertex costs, the cycle walks, the checks) combine their results in a
//! fixed order, so the same graph and options give the identical tour for any thread count.

mod cycles;
mod fleury;
mod hierholzer;
mod switching;
use switching::Allowed;
mod walk;

use crate::error::{Error, Result};
use crate::graph::{EdgeEnd, PatternGraph};
use crate::progress::Progress;
use walk::Slots;

/// Largest vertex degree accepted (the lower bound enumerates the (d−1)!! pairings at a vertex:
/// 10395 for d = 12).
pub const MAX_DEGREE: usize = 12;

/// Default for [`TourOptions::fleury_max_edges`].
pub const DEFAULT_FLEURY_MAX_EDGES: usize = 1_000_000;

/// How the tour is found. See the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TourAlgorithm {
    /// Hierholzer, first unused edge in rotation order (paper baseline).
    Hierholzer,
    /// Hierholzer, smallest turn from the arriving edge (paper baseline).
    HierholzerSmallestTurn,
    /// Fleury, smallest turn among the non-bridges (paper baseline).
    FleurySmallestTurn,
    /// Straight strands merged by a minimum spanning tree of switches.
    #[default]
    StraightMst,
    /// Non-crossing smoothings merged by a minimum spanning tree of switches (never crosses itself).
    NoncrossingMst,
}

/// One traversal of an edge: `forward` means from `edges[edge][0]` to `edges[edge][1]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DirectedEdge {
    pub edge: u32,
    pub forward: bool,
}

impl DirectedEdge {
    /// Vertex the traversal leaves.
    pub fn from(&self, graph: &PatternGraph) -> u32 {
        graph.edges[self.edge as usize][if self.forward { 0 } else { 1 }]
    }
    /// Vertex the traversal arrives at.
    pub fn to(&self, graph: &PatternGraph) -> u32 {
        graph.edges[self.edge as usize][if self.forward { 1 } else { 0 }]
    }
    /// The edge end the traversal leaves from.
    pub fn leaving_end(&self) -> EdgeEnd {
        EdgeEnd { edge: self.edge, end: if self.forward { 0 } else { 1 } }
    }
}

/// Options for [`tour`].
#[derive(Debug, Clone, PartialEq)]
pub struct TourOptions {
    /// Algorithm; default [`TourAlgorithm::StraightMst`].
    pub algorithm: TourAlgorithm,
    /// Vertex the first circuit starts (and ends) at. Default: the vertex of positive degree
    /// nearest the bounding-box minimum corner (ties → lower id), leaving along the first end of
    /// its rotation.
    pub start_vertex: Option<u32>,
    /// First traversal of the first circuit; overrides the default start. If `start_vertex` is
    /// also set it must be this traversal's tail.
    pub start_edge: Option<DirectedEdge>,
    /// Fleury refuses graphs with more edges than this (`OutOfRange`).
    pub fleury_max_edges: usize,
}

impl Default for TourOptions {
    fn default() -> Self {
        TourOptions {
            algorithm: TourAlgorithm::default(),
            start_vertex: None,
            start_edge: None,
            fleury_max_edges: DEFAULT_FLEURY_MAX_EDGES,
        }
    }
}

impl TourOptions {
    /// Chooses the algorithm.
    pub fn with_algorithm(mut self, algorithm: TourAlgorithm) -> Self {
        self.algorithm = algorithm;
        self
    }
    /// Starts the first circuit at vertex `v`.
    pub fn with_start_vertex(mut self, v: u32) -> Self {
        self.start_vertex = Some(v);
        self
    }
    /// Starts the first circuit with traversal `e`.
    pub fn with_start_edge(mut self, e: DirectedEdge) -> Self {
        self.start_edge = Some(e);
        self
    }
    /// Largest edge count Fleury accepts.
    pub fn with_fleury_max_edges(mut self, n: usize) -> Self {
        self.fleury_max_edges = n;
        self
    }
}

/// Measurements of the output tour. Angles in degrees, lengths in mm.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TourMetrics {
    /// Mean turn over all transitions (each circuit's closing transition included).
    pub average_turn_deg: f64,
    /// Largest turn of any transition.
    pub max_turn_deg: f64,
    /// Sum of all turns.
    pub total_turn_deg: f64,
    /// Lower bound per transition: `lower_bound_total_deg / transitions`.
    pub lower_bound_deg: f64,
    /// Σ over vertices of the cheapest pairing's summed turns (no tour can turn less in total).
    pub lower_bound_total_deg: f64,
    /// `average_turn_deg − lower_bound_deg` (≥ 0).
    pub gap_deg: f64,
    /// Points where the walk crosses itself: at each vertex, the number of pairs of its
    /// transitions whose chords cross in the rotation order (1 for a straight 4-valent vertex).
    pub self_crossings: usize,
    /// Travel moves between circuits: `components − 1` (0 for a connected graph).
    pub jumps: usize,
    /// Connected components with edges (= circuits).
    pub components: usize,
    /// Printed length: sum of edge lengths.
    pub length_mm: f64,
    /// Sum of straight travel distances of the jumps (from a circuit's closing vertex to the next start).
    pub jump_length_mm: f64,
    /// Edges in the graph (= traversals in the tour).
    pub edges: usize,
    /// Transitions measured (= edges: each circuit of m edges has m transitions).
    pub transitions: usize,
}

/// A tour: closed circuits in print order, one per component, joined by jumps.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    /// `#E` traversals: all circuits concatenated.
    pub steps: Vec<DirectedEdge>,
    /// `#E` vertex ids: `vertices[i]` is the tail of `steps[i]`. A circuit closes back at its
    /// first vertex; [`Tour::closed_vertices`] repeats it.
    pub vertices: Vec<u32>,
    /// `#circuits + 1` offsets into `steps`/`vertices`: circuit c is `[offsets[c], offsets[c+1])`.
    pub circuit_offsets: Vec<u32>,
    /// Measurements of exactly this output.
    pub metrics: TourMetrics,
}

impl Tour {
    /// Number of closed circuits (= components).
    pub fn circuit_count(&self) -> usize {
        self.circuit_offsets.len().saturating_sub(1)
    }
    /// Traversals of circuit `c`.
    pub fn circuit(&self, c: usize) -> &[DirectedEdge] {
        &self.steps[self.circuit_offsets[c] as usize..self.circuit_offsets[c + 1] as usize]
    }
    /// Vertex ids of circuit `c` with the first repeated at the end (a closed polyline).
    pub fn closed_vertices(&self, c: usize) -> Vec<u32> {
        let vs = &self.vertices[self.circuit_offsets[c] as usize..self.circuit_offsets[c + 1] as usize];
        let mut out = vs.to_vec();
        if let Some(&first) = vs.first() {
            out.push(first);
        }
        out
    }
}

/// Finds a tour over every edge of `graph`.
///
/// Inputs: `graph` with even degrees ≤ [`MAX_DEGREE`] (isolated vertices are ignored);
/// `options`. Output: one closed circuit per connected component, in print order, with metrics.
/// Errors: odd degree (`InvalidArgument` naming vertex and degree); degree > `MAX_DEGREE` or
/// Fleury above its edge limit (`OutOfRange`); a bad start (`InvalidArgument`); `Cancelled`.
pub fn tour(graph: &PatternGraph, options: &TourOptions, progress: &mut Progress) -> Result<Tour> {
    graph.validate()?;
    for v in 0..graph.vertex_count() as u32 {
        let d = graph.degree(v);
        if d % 2 == 1 {
            return Err(Error::invalid("graph", format!("vertex {v} has odd degree {d}; a closed tour needs every vertex of even degree")));
        }
        if d > MAX_DEGREE {
            return Err(Error::out_of_range(format!("degree of vertex {v}"), d as f64, 0.0, MAX_DEGREE as f64));
        }
    }
    if options.algorithm == TourAlgorithm::FleurySmallestTurn && graph.edge_count() > options.fleury_max_edges {
        return Err(Error::out_of_range(
            "graph.edge_count() (Fleury limit, TourOptions::fleury_max_edges)",
            graph.edge_count() as f64,
            0.0,
            options.fleury_max_edges as f64,
        ));
    }
    let slots = Slots::new(graph);
    let first = first_start_slot(graph, &slots, options)?;
    progress.report(0.0)?;
    let (components, starts) = match first {
        Some(s) => walk::component_starts(graph, &slots, s),
        None => (0, Vec::new()),
    };
    let (circuits, lb, pairing): (Vec<Vec<u32>>, Option<f64>, Option<FinalPairing>) = {
        let mut sub = progress.sub(0.0, 0.9);
        match options.algorithm {
            TourAlgorithm::Hierholzer => (hierholzer::hierholzer(graph, &slots, &starts, false, &mut sub)?, None, None),
            TourAlgorithm::HierholzerSmallestTurn => (hierholzer::hierholzer(graph, &slots, &starts, true, &mut sub)?, None, None),
            TourAlgorithm::FleurySmallestTurn => (fleury::fleury(graph, &slots, &starts, &mut sub)?, None, None),
            TourAlgorithm::StraightMst => {
                let (c, lb, p, turns) = switching::mst_circuits(graph, &slots, &starts, components, Allowed::Any, &mut sub)?;
                (c, Some(lb), Some((p, turns)))
            }
            TourAlgorithm::NoncrossingMst => {
                let (c, lb, p, turns) = switching::mst_circuits(graph, &slots, &starts, components, Allowed::NonCrossing, &mut sub)?;
                (c, Some(lb), Some((p, turns)))
            }
        }
    };
    progress.report(0.9)?;
    let t = walk::assemble(graph, &slots, &circuits, lb, pairing.as_ref().map(|(p, t)| (&p[..], t)))?;
    progress.report(1.0)?;
    Ok(t)
}

/// The MST algorithms' final transition system (`partner`, `2·#E` slots) and the turns at its
/// vertices of degree 2 and 4, which [`walk::assemble`] reuses.
type FinalPairing = (Vec<u32>, walk::PairTurns);

/// The leaving slot of the first circuit, or None for a graph without edges.
fn first_start_slot(graph: &PatternGraph, slots: &Slots, options: &TourOptions) -> Result<Option<u32>> {
    let n = graph.vertex_count();
    if let Some(v) = options.start_vertex {
        if v as usize >= n || graph.degree(v) == 0 {
            return Err(Error::invalid("options.start_vertex", format!("vertex {v} does not exist or has no edges ({n} vertices)")));
        }
    }
    if let Some(e) = options.start_edge {
        if e.edge as usize >= graph.edge_count() {
            return Err(Error::invalid("options.start_edge", format!("edge {} out of range for {} edges", e.edge, graph.edge_count())));
        }
        if let Some(v) = options.start_vertex {
            if e.from(graph) != v {
                return Err(Error::invalid(
                    "options.start_edge",
                    format!(
                        "edge {} {} leaves vertex {}, not start_vertex {v}",
                        e.edge,
                        if e.forward { "forward" } else { "backward" },
                        e.from(graph)
                    ),
                ));
            }
        }
        return Ok(Some(slots.slot_of(e.leaving_end())));
    }
    if graph.edge_count() == 0 {
        return Ok(None);
    }
    let v = match options.start_vertex {
        Some(v) => v,
        None => walk::default_start_vertex(graph),
    };
    Ok(Some(graph.rotation_offsets[v as usize]))
}
