//! Stage timings at 10k, 100k and 1M points, and the ratio of our triangulation stage to
//! spade's bare `bulk_load` of the same points, measured in the same run.
//!
//! `cargo bench --bench stages` (all sizes) or `cargo bench --bench stages -- --quick` (10k).
//! `-- --sizes 100000,1000000` picks the sizes; `-- --no-later` skips the stages after
//! triangulation; `-- --no-poisson` skips the Poisson-disk sampler; `-- --repeats N` runs the
//! stages after triangulation, and the samplers at 1M, N times each and reports the minimum
//! (default 1: on the 2-core machine single runs of one build vary by up to 1.3×).
//! Each timed step runs `REPEATS` times and the minimum is reported, so a busy machine skews
//! the figures less; the triangulation runs alternate ours and spade's for the same reason.
//!
//! The baseline `spade bulk` is `DelaunayTriangulation::bulk_load` of the sample points exactly as
//! the dithering returned them (same order): what our stage is given. Our stage also inserts the
//! V_b resampled boundary vertices (printed), so `bulk+ring` times spade on the samples followed
//! by those ring vertices, and `ratio+ring` compares with that.

use decayfab::alignment::align;
use decayfab::dithering::{dither, CountMode, DitherOptions, MeshKind, Method};
use decayfab::field::{ConstantField, Rotated};
use decayfab::graph::medial_graph;
use decayfab::mapping::{sample_grid, Falloff, MaterialDensity, PointSource, RadialProfile, StrandFamilies};
use decayfab::pipeline::PipelineOptions;
use decayfab::quadrangulation::quadrangulate;
use decayfab::shape::TargetShape;
use decayfab::toolpath::{toolpath, ToolpathOptions};
use decayfab::tour::{tour, TourOptions};
use decayfab::triangulation::{triangulate, TriangulationOptions};
use decayfab::{DVec2, Progress};
use spade::{DelaunayTriangulation, Point2, Triangulation as _};
use std::sync::Arc;
use std::time::Instant;

const REPEATS: usize = 3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |name: &str| args.iter().any(|a| a == name);
    let later_stages = !flag("--no-later");
    let poisson = !flag("--no-poisson");
    let repeats: usize = match args.iter().position(|a| a == "--repeats") {
        Some(i) => args.get(i + 1).and_then(|s| s.parse().ok()).filter(|&n| n >= 1).expect("--repeats needs a count ≥ 1"),
        None => 1,
    };
    let sizes: Vec<usize> = match args.iter().position(|a| a == "--sizes") {
        Some(i) => args
            .get(i + 1)
            .expect("--sizes needs a comma-separated list")
            .split(',')
            .map(|s| s.trim().parse().expect("--sizes: point counts"))
            .collect(),
        None if flag("--quick") => vec![10_000],
        None => vec![10_000, 100_000, 1_000_000],
    };
    println!(
        "decayfab stage benchmark ({} rayon threads; min of {REPEATS} runs, samplers at 1M min of {repeats}; ms)",
        rayon::current_num_threads()
    );
    println!(
        "{:>9} {:>9} {:>10} {:>10} {:>11} {:>11} {:>8} {:>11} {:>11} {:>7} {:>10}",
        "points", "map", "lbg", "poisson", "triangulate", "spade bulk", "V_b", "bulk+ring", "mesh check", "ratio", "ratio+ring"
    );
    let mut later = Vec::new();
    for &n in &sizes {
        later.push(bench_size(n, poisson, later_stages, repeats));
    }
    if !later_stages {
        return;
    }
    println!();
    println!("later stages on the same meshes (min of {repeats} runs each; ms)");
    println!("{:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}", "points", "align", "quads", "medial", "tour", "toolpath", "2..8 total");
    for row in later {
        println!(
            "{:>9} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>12.1}",
            row.points,
            row.align_ms,
            row.quad_ms,
            row.graph_ms,
            row.tour_ms,
            row.toolpath_ms,
            row.lbg_ms + row.triangulate_ms + row.align_ms + row.quad_ms + row.graph_ms + row.tour_ms + row.toolpath_ms
        );
    }
}

/// Times of the stages after triangulation, in ms, plus the earlier ones for the total.
#[derive(Default)]
struct LaterStages {
    points: usize,
    lbg_ms: f64,
    triangulate_ms: f64,
    align_ms: f64,
    quad_ms: f64,
    graph_ms: f64,
    tour_ms: f64,
    toolpath_ms: f64,
}

fn bench_size(n: usize, poisson: bool, later_stages: bool, repeats: usize) -> LaterStages {
    // A 1000 mm square with a graded point source, so the samplers see a real density range.
    let shape = TargetShape::square(1000.0).unwrap();
    let source = PointSource::new(DVec2::splat(500.0), RadialProfile::new(700.0).with_falloff(Falloff::Smoothstep)).unwrap();
    let material = MaterialDensity::new(Arc::new(source), 1.0, 4.0, StrandFamilies::Two).unwrap();

    // Mapping: evaluate ρ on a grid with as many cells as points.
    let cell = (shape.area() / n as f64).sqrt();
    let map_ms = min_ms(|| {
        sample_grid(material.map().as_ref(), &shape, cell).unwrap();
    });

    let options = DitherOptions::default().mesh(MeshKind::Quad).count(CountMode::Count(n)).seed(3);
    // The samplers take seconds at 1M points: `repeats` runs each there.
    let sampler_repeats = if n >= 1_000_000 { repeats } else { REPEATS };
    let mut stipple = None;
    let lbg_ms = min_ms_of(sampler_repeats, || stipple = Some(dither(&shape, &material, &options, &mut Progress::none()).unwrap()));
    let stipple = stipple.unwrap();
    let poisson_ms = if poisson {
        min_ms_of(sampler_repeats, || {
            dither(&shape, &material, &options.clone().method(Method::PoissonDisk), &mut Progress::none()).unwrap();
        })
    } else {
        f64::NAN
    };

    let density = stipple.density.clone();
    let spacing = move |p: DVec2| density.spacing(p);
    let tri_options = TriangulationOptions::default();
    let mut tri = None;
    let (mut ours_best, mut bare_best, mut ring_best) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    // Baselines: the samples as given, and the samples followed by the ring vertices our stage
    // adds (taken from a first run's boundary).
    let samples: Vec<Point2<f64>> = stipple.points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let first = triangulate(&shape, &stipple.points, &spacing, &tri_options, &mut Progress::none()).unwrap();
    let mut with_ring = samples.clone();
    with_ring.extend((0..first.mesh.num_vertices() as u32).filter(|&v| first.mesh.is_boundary_vertex(v)).map(|v| {
        let p = first.mesh.positions()[v as usize];
        Point2::new(p.x, p.y)
    }));
    let vb = first.boundary_vertex_count;
    drop(first);
    for _ in 0..REPEATS {
        let t = Instant::now();
        tri = Some(triangulate(&shape, &stipple.points, &spacing, &tri_options, &mut Progress::none()).unwrap());
        ours_best = ours_best.min(ms(t));
        let t = Instant::now();
        let bare = DelaunayTriangulation::<Point2<f64>>::bulk_load(samples.clone()).unwrap();
        bare_best = bare_best.min(ms(t));
        assert_eq!(bare.num_vertices(), samples.len());
        drop(bare);
        let t = Instant::now();
        let bare = DelaunayTriangulation::<Point2<f64>>::bulk_load(with_ring.clone()).unwrap();
        ring_best = ring_best.min(ms(t));
        assert_eq!(bare.num_vertices(), with_ring.len());
    }
    let tri = tri.unwrap();
    let check_ms = min_ms(|| {
        tri.mesh.validate().unwrap();
    });
    println!(
        "{:>9} {:>9.1} {:>10.1} {:>10.1} {:>11.1} {:>11.1} {:>8} {:>11.1} {:>11.1} {:>6.2}x {:>9.2}x",
        stipple.achieved_count,
        map_ms,
        lbg_ms,
        poisson_ms,
        ours_best,
        bare_best,
        vb,
        ring_best,
        check_ms,
        ours_best / bare_best,
        ours_best / ring_best
    );

    if !later_stages {
        return LaterStages { points: stipple.achieved_count, lbg_ms, triangulate_ms: ours_best, ..LaterStages::default() };
    }
    // Stages 4–8 with a constant field, as the pipeline runs them for the medial pattern.
    let field = ConstantField::new(0.0).unwrap();
    let mesh_field = Rotated::new(&field, 45.0).unwrap();
    // The pipeline's own stage options (lattice alignment, quads of η ≥ 0.6).
    let pipeline = PipelineOptions::default();
    let mut best = LaterStages { points: stipple.achieved_count, lbg_ms, triangulate_ms: ours_best, ..LaterStages::default() };
    for run in 0..repeats {
        let keep = |best: &mut f64, t: Instant| *best = if run == 0 { ms(t) } else { best.min(ms(t)) };
        let t = Instant::now();
        let aligned = align(&tri.mesh, &shape, &mesh_field, &spacing, pipeline.align.as_ref().unwrap(), &mut Progress::none()).unwrap();
        keep(&mut best.align_ms, t);
        let t = Instant::now();
        let quads = quadrangulate(&aligned.mesh, &mesh_field, &pipeline.quad, &mut Progress::none()).unwrap();
        keep(&mut best.quad_ms, t);
        let t = Instant::now();
        let graph = medial_graph(&quads.mesh).unwrap().graph;
        keep(&mut best.graph_ms, t);
        let t = Instant::now();
        let walk = tour(&graph, &TourOptions::default(), &mut Progress::none()).unwrap();
        keep(&mut best.tour_ms, t);
        let t = Instant::now();
        toolpath(&graph, &walk, &shape, &ToolpathOptions::default(), &mut Progress::none()).unwrap();
        keep(&mut best.toolpath_ms, t);
    }
    best
}

fn min_ms(f: impl FnMut()) -> f64 {
    min_ms_of(REPEATS, f)
}

fn min_ms_of(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            ms(t)
        })
        .fold(f64::INFINITY, f64::min)
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
