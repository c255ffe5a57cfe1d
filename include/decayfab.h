/*
 * decayfab — density-graded continuous robot toolpaths for water-based biopolymer parts that
 * decay by design (after "Designing (for) Decay", MIT Mediated Matter). C API.
 *
 * Units: millimetres everywhere; angles carry their unit in their name (_deg, _rad).
 *
 * Quick start: a closed curve and a grey image in, toolpath points and G-code out. `outer` is
 * the curve's points (x0, y0, x1, y1, ... mm; holes go where the NULL, NULL, 0 are), `grey` the
 * image's 8-bit pixels (row 0 at the top; white = dense = bead spacing 1.5 mm, black = 6 mm),
 * stretched over the 150 x 150 mm square at the origin. Each call returns DECAYFAB_OK (0) or a
 * negative DECAYFAB_ERROR_* code, and decayfab_last_error_message() says why; xyz[3 * i + 0..2],
 * i < count, are the points in print order until the toolpath is freed.
 * (examples/c/quickstart.c is this code with a hole and every status checked.)
 *
 *     double outer[8] = {0, 0, 150, 0, 150, 150, 0, 150};
 *     static uint8_t grey[64 * 64];
 *     decayfab_shape *shape = NULL;
 *     decayfab_map *rho = NULL;
 *     decayfab_material *material = NULL;
 *     decayfab_pipeline_result *result = NULL;
 *     decayfab_toolpath *toolpath = NULL;
 *     const double *xyz = NULL;
 *     size_t count = 0;
 *     int32_t status;
 *
 *     status = decayfab_shape_new(outer, 4, NULL, NULL, 0, &shape);
 *     if (!status) status = decayfab_map_new_gray_pixels(grey, 64, 64, 8, 0, 0, 150, 150, NULL, &rho);
 *     if (!status) status = decayfab_material_new(rho, 1.5, 6.0, DECAYFAB_STRANDS_TWO, &material);
 *     if (!status) status = decayfab_pipeline_run(shape, material, NULL, NULL, NULL, NULL, &result);
 *     if (!status) status = decayfab_pipeline_result_toolpath(result, &toolpath);
 *     if (!status) status = decayfab_toolpath_points(toolpath, &xyz, &count);
 *     if (!status) status = decayfab_toolpath_write_gcode(toolpath, NULL, "part.gcode");
 *     decayfab_toolpath_free(toolpath);
 *     decayfab_pipeline_result_free(result);
 *     decayfab_material_free(material);
 *     decayfab_map_free(rho);
 *     decayfab_shape_free(shape);
 *
 * Language: ISO C89/C90 or later (C-style comments only), or C++; the header includes
 * <stddef.h> and <stdint.h> (a C89 compiler must supply the latter, as GCC, Clang and MSVC do).
 *
 * Conventions
 * - Every fallible function returns an int32_t status: DECAYFAB_OK (0) or a negative
 *   DECAYFAB_ERROR_* code (stable). On failure nothing has been written to any output, and
 *   decayfab_last_error_message() gives a message naming the argument and its bad value.
 * - Handles are opaque. decayfab_<noun>_new*() creates one, decayfab_<noun>_free() releases it
 *   (NULL is a no-op; a double free is detected and ignored). Passing a freed handle, or a
 *   handle of another kind, gives DECAYFAB_ERROR_INVALID_HANDLE.
 * - A const handle argument is not modified. Accessors return const pointers into the handle,
 *   valid until the handle is freed; never free() them (the library owns its memory).
 * - Options structs start with uint32_t struct_size = sizeof(the struct); fill them with the
 *   matching *_options_default() function. A NULL options pointer means the defaults.
 * - Points are interleaved double xy[2*n] (or xyz[3*n], RhinoCommon Point3d layout); faces are
 *   int32_t[4*m], the fourth index equal to the third for a triangle (RhinoCommon MeshFace).
 * - Flags are uint32_t 0 or 1; enums are uint32_t DECAYFAB_* constants; anything else is
 *   DECAYFAB_ERROR_INVALID_ARGUMENT.
 * - Long functions take a decayfab_progress_fn and its user_data: called on the calling thread;
 *   returning non-zero cancels (DECAYFAB_ERROR_CANCELLED, outputs untouched).
 * - No function aborts the process: panics are caught and reported as DECAYFAB_ERROR_INTERNAL.
 *
 * Thread safety
 * - Distinct handles may be used from different threads at the same time.
 * - One handle must not be freed or mutated while another thread uses it; functions taking a
 *   const handle may share it across threads.
 * - The last error message is per thread.
 * - Callbacks (progress functions, user density functions from decayfab_map_new_function)
 *   are only ever called on the thread that made the C call that calls them, one call at a
 *   time, never after that call has returned. A call that may evaluate a user density
 *   function (on a map built from one, directly or through maps, materials, fields, points,
 *   meshes or results made from it) does its work on the calling thread alone; other calls use
 *   the library's worker threads (rayon). Results are the same either way (byte for byte).
 *   A thread that ran user density functions keeps about 7 KB of thread-pool state until the
 *   process exits.
 *
 * ABI policy: before 1.0 a minor version may break the ABI; the library's file name carries
 * major.minor (libdecayfab.so.0.1 as SONAME, libdecayfab.0.1.dylib, decayfab-0.1.dll) so that
 * two versions never stand in for each other. From 1.0 a minor version only adds. Every
 * change is listed in CHANGELOG.md. Compare decayfab_version() with DECAYFAB_VERSION at
 * start-up.
 *
 * Licence: MIT OR Apache-2.0.
 */

#ifndef DECAYFAB_H
#define DECAYFAB_H

/* Generated by cbindgen from src/capi/ (see cbindgen.toml). Do not edit: regenerate with
   DECAYFAB_BLESS=1 cargo test --test suite c_header */

#include <stddef.h>
#include <stdint.h>

/* The version of this header, from Cargo.toml; compare with decayfab_version(). */
#define DECAYFAB_VERSION_MAJOR 0
#define DECAYFAB_VERSION_MINOR 1
#define DECAYFAB_VERSION_PATCH 0
#define DECAYFAB_VERSION_STRING "0.1.0"
#define DECAYFAB_VERSION ((DECAYFAB_VERSION_MAJOR << 16) | (DECAYFAB_VERSION_MINOR << 8) | DECAYFAB_VERSION_PATCH)

/**
 * Success.
 */
#define DECAYFAB_OK 0

/**
 * A pointer argument that must not be NULL was NULL.
 */
#define DECAYFAB_ERROR_NULL_ARGUMENT -1

/**
 * An argument is outside its domain (bad geometry, unknown enum value, wrong struct_size...).
 */
#define DECAYFAB_ERROR_INVALID_ARGUMENT -2

/**
 * A number or count lies outside its documented range.
 */
#define DECAYFAB_ERROR_OUT_OF_RANGE -3

/**
 * A number is NaN or infinite.
 */
#define DECAYFAB_ERROR_NON_FINITE -4

/**
 * A caller buffer is too small; the needed size has been written to the size output.
 */
#define DECAYFAB_ERROR_BUFFER_TOO_SMALL -5

/**
 * Reading or writing a file failed.
 */
#define DECAYFAB_ERROR_IO -6

/**
 * A file's content is not a supported or valid format.
 */
#define DECAYFAB_ERROR_FORMAT -7

/**
 * The progress callback asked to stop; outputs are untouched.
 */
#define DECAYFAB_ERROR_CANCELLED -8

/**
 * A bug in decayfab (a caught panic or a broken invariant); the message says where.
 */
#define DECAYFAB_ERROR_INTERNAL -9

/**
 * A handle argument is not a live handle of the expected kind (freed, or another kind).
 */
#define DECAYFAB_ERROR_INVALID_HANDLE -10

/**
 * Largest element count any array argument may have (2^31 − 1, so that counts fit `int32_t`
 * face indices and .NET array lengths).
 */
#define DECAYFAB_MAX_ARRAY_LEN (size_t)INT32_MAX

/**
 * Spacing term x‴ = (x1 + x3)/2, the rule of Lai, Kobbelt and Hu verbatim.
 */
#define DECAYFAB_RELOCATION_LKH 0

/**
 * Spacing term splitting [x3, x1] in the ratio of the target spacings, so a graded spacing is
 * kept (the default; the same as LKH where the spacing is uniform).
 */
#define DECAYFAB_RELOCATION_SPACING_WEIGHTED 1

/**
 * Square-lattice rule: every neighbour offset rounded to the local square lattice (sides s,
 * diagonals s√2); ignores alpha and beta.
 */
#define DECAYFAB_RELOCATION_LATTICE 2

/**
 * Align to the given field exactly as it is.
 */
#define DECAYFAB_FIELD_AS_IS 0

/**
 * Smooth the field at the mesh vertices first (the `smooth_*` options) and align to the result
 * (the default).
 */
#define DECAYFAB_FIELD_SMOOTH 1

/**
 * The deviation histogram of the input mesh.
 */
#define DECAYFAB_ALIGN_BEFORE 0

/**
 * The deviation histogram of the aligned mesh.
 */
#define DECAYFAB_ALIGN_AFTER 1

/**
 * Weighted Linde–Buzo–Gray stippling (the default): the point density follows the target exactly.
 */
#define DECAYFAB_DITHER_LBG 0

/**
 * Weighted Lloyd relaxation (Secord 2002).
 */
#define DECAYFAB_DITHER_LLOYD 1

/**
 * Variable-radius Poisson disk sampling (Bridson).
 */
#define DECAYFAB_DITHER_POISSON_DISK 2

/**
 * Serpentine Floyd–Steinberg error diffusion on a raster (the paper-style baseline).
 */
#define DECAYFAB_DITHER_FLOYD_STEINBERG 3

/**
 * Points for a square grid of edge a: n = L²/4 points per mm² (the default).
 */
#define DECAYFAB_MESH_KIND_QUAD 0

/**
 * Points for equilateral triangles: n = L²/(6√3).
 */
#define DECAYFAB_MESH_KIND_TRIANGLE 1

/**
 * Points for quads whose medial graph is the path at bead spacing s (edge √2·s): n = L²/8.
 */
#define DECAYFAB_MESH_KIND_QUAD_MEDIAL 2

/**
 * n(x) straight from the material density, unscaled (the default).
 */
#define DECAYFAB_COUNT_FROM_SPACING 0

/**
 * n(x) scaled so that about `point_count` points are made.
 */
#define DECAYFAB_COUNT_POINTS 1

/**
 * L(x) scaled so that ∫L dA equals `material_budget_mm` (mm of bead path).
 */
#define DECAYFAB_COUNT_MATERIAL_BUDGET 2

/**
 * Most points `decayfab_dither` makes (10^7).
 */
#define DECAYFAB_DITHER_MAX_POINTS 10000000

/**
 * Boundary vertices are ordinary vertices (the default).
 */
#define DECAYFAB_CROSS_BOUNDARY_OFF 0

/**
 * Boundary vertices are pulled towards the boundary direction with weight `boundary_weight`.
 */
#define DECAYFAB_CROSS_BOUNDARY_SOFT 1

/**
 * Boundary vertices are fixed to the boundary direction.
 */
#define DECAYFAB_CROSS_BOUNDARY_HARD 2

/**
 * Falloff w(t) = 1 − t, t = distance / radius.
 */
#define DECAYFAB_FALLOFF_LINEAR 0

/**
 * Falloff w(t) = 1 − (3t² − 2t³) (the default).
 */
#define DECAYFAB_FALLOFF_SMOOTHSTEP 1

/**
 * Truncated Gaussian falloff, σ = radius / 3, shifted so that w(1) = 0.
 */
#define DECAYFAB_FALLOFF_GAUSSIAN 2

/**
 * Outside the image rectangle, ρ is the nearest edge pixel's value (the default).
 */
#define DECAYFAB_OUTSIDE_CLAMP_TO_EDGE 0

/**
 * Outside the image rectangle, ρ is `outside_fill`.
 */
#define DECAYFAB_OUTSIDE_FILL 1

/**
 * An alpha channel is dropped (the default).
 */
#define DECAYFAB_ALPHA_IGNORE 0

/**
 * Colours are composited over the grey `alpha_background`: g' = a·g + (1 − a)·b.
 */
#define DECAYFAB_ALPHA_OVER_BACKGROUND 1

/**
 * max ρᵢ.
 */
#define DECAYFAB_COMBINE_MAX 0

/**
 * min ρᵢ.
 */
#define DECAYFAB_COMBINE_MIN 1

/**
 * min(1, Σ ρᵢ).
 */
#define DECAYFAB_COMBINE_ADD 2

/**
 * Π ρᵢ.
 */
#define DECAYFAB_COMBINE_MULTIPLY 3

/**
 * Σ wᵢ ρᵢ / Σ wᵢ with the given weights.
 */
#define DECAYFAB_COMBINE_BLEND 4

/**
 * T(ρ) = 1 − ρ.
 */
#define DECAYFAB_TRANSFER_INVERT 0

/**
 * T(ρ) = ρ^γ, γ = `parameters[0]` > 0.
 */
#define DECAYFAB_TRANSFER_GAMMA 1

/**
 * T(ρ) = clamp(ρ, lo, hi) with lo = `parameters[0]`, hi = `parameters[1]`, 0 ≤ lo ≤ hi ≤ 1.
 */
#define DECAYFAB_TRANSFER_CLAMP 2

/**
 * Piecewise linear through (x, y) pairs `parameters[2 * k]`: x strictly increasing in [0, 1],
 * y in [0, 1], at least 2 pairs; constant beyond the ends.
 */
#define DECAYFAB_TRANSFER_TABLE 3

/**
 * One family of parallel strands: L = 1/s.
 */
#define DECAYFAB_STRANDS_ONE 1

/**
 * Two crossing families (the medial pattern, grids): L = 2/s (the default of the pipeline).
 */
#define DECAYFAB_STRANDS_TWO 2

/**
 * One grey value per pixel.
 */
#define DECAYFAB_CHANNELS_GREY 1

/**
 * Grey, alpha.
 */
#define DECAYFAB_CHANNELS_GREY_ALPHA 2

/**
 * Red, green, blue (grey = Rec. 709 luma of the stored channels).
 */
#define DECAYFAB_CHANNELS_RGB 3

/**
 * Red, green, blue, alpha.
 */
#define DECAYFAB_CHANNELS_RGBA 4

/**
 * Derivative by central differences (one-sided at the image border; the default).
 */
#define DECAYFAB_DERIVATIVE_CENTRAL_DIFFERENCES 0

/**
 * Derivative of a Gaussian of σ = `derivative_sigma_mm` (≥ half a pixel after resampling).
 */
#define DECAYFAB_DERIVATIVE_GAUSSIAN 1

/**
 * Fit ln(q/q₀) = −λ(t − t₀) (the default).
 */
#define DECAYFAB_FIT_THROUGH_ORIGIN 0

/**
 * Fit ln(q/q₀) = a − λ(t − t₀).
 */
#define DECAYFAB_FIT_FREE_INTERCEPT 1

/**
 * The series holds m̃ values (mm⁻²; the default).
 */
#define DECAYFAB_QUANTITY_M_TILDE 0

/**
 * The series holds m values (dimensionless).
 */
#define DECAYFAB_QUANTITY_M 1

/**
 * The series holds m per area values (mm⁻²).
 */
#define DECAYFAB_QUANTITY_M_PER_AREA 2

/**
 * Time axis in seconds.
 */
#define DECAYFAB_TIME_UNIT_SECONDS 0

/**
 * Time axis in hours (the default).
 */
#define DECAYFAB_TIME_UNIT_HOURS 1

/**
 * Time axis in days.
 */
#define DECAYFAB_TIME_UNIT_DAYS 2

/**
 * The table's x values are line spacings s, mm (L = strand families / s).
 */
#define DECAYFAB_ABSCISSA_SPACING_MM 0

/**
 * The table's x values are path lengths per area L, 1/mm.
 */
#define DECAYFAB_ABSCISSA_LENGTH_DENSITY 1

/**
 * The table's y values are half-lives t½, s.
 */
#define DECAYFAB_RESPONSE_HALF_LIFE_S 0

/**
 * The table's y values are dissociation rates λ, 1/s (t½ = ln 2 / λ).
 */
#define DECAYFAB_RESPONSE_RATE_PER_S 1

/**
 * Piecewise linear in (L, t½).
 */
#define DECAYFAB_INTERPOLATION_LINEAR 0

/**
 * Piecewise linear in (ln L, ln t½).
 */
#define DECAYFAB_INTERPOLATION_LOG_LOG 1

/**
 * Medial graph pattern (the default): Eulerian for any face mix; the mesh follows the field
 * rotated by 45° so that the straight strands run along the field at the bead spacing.
 */
#define DECAYFAB_PATTERN_MEDIAL 0

/**
 * Dual graph pattern: face centroids joined across edges, boundary pairing, doubled edges
 * where parity needs them.
 */
#define DECAYFAB_PATTERN_DUAL 1

/**
 * The paper's d1: a point source at the centre of a 150 × 150 mm square (4383 mm printed).
 */
#define DECAYFAB_SAMPLE_POINT_SOURCE 0

/**
 * The paper's d2: a line source across the middle (4459 mm printed).
 */
#define DECAYFAB_SAMPLE_LINE_SOURCE 1

/**
 * The paper's d3: a gyroid function source (4489 mm printed).
 */
#define DECAYFAB_SAMPLE_GYROID 2

/**
 * The paper's d4: an image source, dense along the perimeter (8526 mm printed).
 */
#define DECAYFAB_SAMPLE_IMAGE 3

/**
 * The paper's greedy pairing: diagonals by deviation from the field, most diagonal first.
 */
#define DECAYFAB_QUAD_GREEDY 0

/**
 * Weighted matching (greedy by weight, then augmenting paths and exchanges; the default).
 */
#define DECAYFAB_QUAD_MATCHING 1

/**
 * Pattern only (the default).
 */
#define DECAYFAB_EXTRA_PASS_NONE 0

/**
 * The shape's bounding box, printed after the pattern in every layer.
 */
#define DECAYFAB_EXTRA_PASS_BOUNDING_BOX 1

/**
 * The shape's outer ring, printed after the pattern in every layer.
 */
#define DECAYFAB_EXTRA_PASS_PERIMETER 2

/**
 * The shape's outer ring and every hole ring, printed after the pattern in every layer.
 */
#define DECAYFAB_EXTRA_PASS_PERIMETER_WITH_HOLES 3

/**
 * A point of a segment extruding the tour.
 */
#define DECAYFAB_SEGMENT_PATTERN 0

/**
 * A point of a segment extruding the extra pass.
 */
#define DECAYFAB_SEGMENT_PASS 1

/**
 * A point of a travel move (extruder off).
 */
#define DECAYFAB_SEGMENT_TRAVEL 2

/**
 * Per point: 1 if the point belongs to an extrusion segment (pattern or pass), 0 for travel.
 */
#define DECAYFAB_POINT_ARRAY_EXTRUDE 0

/**
 * Per point: the layer index, from 0 at the bottom.
 */
#define DECAYFAB_POINT_ARRAY_LAYER 1

/**
 * Per point: the segment index, counted from 0 across all layers.
 */
#define DECAYFAB_POINT_ARRAY_SEGMENT 2

/**
 * Per point: the segment kind, a `DECAYFAB_SEGMENT_*` value.
 */
#define DECAYFAB_POINT_ARRAY_KIND 3

/**
 * Hierholzer's algorithm, taking the first unused edge in rotation order (paper baseline).
 */
#define DECAYFAB_TOUR_HIERHOLZER 0

/**
 * Hierholzer's algorithm, taking the unused edge of smallest turn (the paper's heuristic).
 */
#define DECAYFAB_TOUR_HIERHOLZER_SMALLEST_TURN 1

/**
 * Fleury's algorithm, smallest turn among the non-bridges (at most `fleury_max_edges` edges).
 */
#define DECAYFAB_TOUR_FLEURY_SMALLEST_TURN 2

/**
 * Straight strands merged by a minimum spanning tree of switches (the default; lowest turns).
 */
#define DECAYFAB_TOUR_STRAIGHT_MST 3

/**
 * Non-crossing smoothings merged by a minimum spanning tree of switches (never crosses itself).
 */
#define DECAYFAB_TOUR_NONCROSSING_MST 4

/**
 * The first circuit starts at the vertex of positive degree nearest the bounding box's minimum
 * corner (ties: lower id), leaving along the first edge of its rotation (the default).
 */
#define DECAYFAB_TOUR_START_DEFAULT 0

/**
 * The first circuit starts at `start_vertex`.
 */
#define DECAYFAB_TOUR_START_VERTEX 1

/**
 * The first circuit starts by traversing edge `start_edge`, in the direction `start_forward`.
 */
#define DECAYFAB_TOUR_START_EDGE 2

/**
 * Target spacing: from `material` if it is given, else the spacing carried by the input (the
 * density dithered points were sampled for; the spacing a mesh was triangulated or aligned
 * to), else an error (the default).
 */
#define DECAYFAB_SPACING_AUTO 0

/**
 * Target spacing from the `material` argument (must not be NULL) for the options' `mesh_kind`:
 * d(x) = 1 / (√k · L(x)) with k = 1/4 (quad), 1/(6√3) (triangle), 1/8 (quad medial).
 */
#define DECAYFAB_SPACING_MATERIAL 1

/**
 * Target spacing carried by the input points or mesh (an error if it carries none).
 */
#define DECAYFAB_SPACING_INPUT 2

/**
 * The same target spacing everywhere: the options' `spacing_mm` (> 0).
 */
#define DECAYFAB_SPACING_CONSTANT 3

/**
 * A monotone calibration table: bead density → half-life (opaque, immutable).
 */
typedef struct decayfab_calibration decayfab_calibration;

/**
 * A direction field: an angle (a cross, defined modulo 90°) at every point of the plane (opaque,
 * immutable). Fields built from other handles keep what they need: the inputs may be freed.
 */
typedef struct decayfab_field decayfab_field;

/**
 * An Eulerian pattern graph with its rotation system (opaque): vertices in the plane (mm),
 * straight edges between them. Immutable once created.
 */
typedef struct decayfab_graph decayfab_graph;

/**
 * A greyscale raster placed in mm (opaque): W × H values g, row-major with row 0 at the top
 * (max y), at a pitch of mm_per_px, covering [min_x, min_x + W·p] × [min_y, min_y + H·p].
 * New images have their lower-left corner at (0, 0). Immutable once created.
 */
typedef struct decayfab_grey_image decayfab_grey_image;

/**
 * A density map ρ(x) ∈ [0, 1] over the plane, x in mm (opaque). Maps are immutable and may
 * be shared: combining or wrapping a map keeps what it needs, so the inputs may be freed.
 */
typedef struct decayfab_map decayfab_map;

/**
 * Material density L(x) (bead path length per area, 1/mm) from a map and a spacing range (opaque).
 */
typedef struct decayfab_material decayfab_material;

/**
 * A polygon mesh in mm: triangles, quads and mixed faces, every face counter-clockwise
 * (opaque, immutable). Made by `decayfab_mesh_new*`, the mesh readers, or a stage
 * (`decayfab_triangulate`, `decayfab_align`, `decayfab_quadrangulate`), whose report it then holds.
 */
typedef struct decayfab_mesh decayfab_mesh;

/**
 * The result of `decayfab_pipeline_run` (opaque): every intermediate and the metrics.
 * Immutable once created.
 */
typedef struct decayfab_pipeline_result decayfab_pipeline_result;

/**
 * A point set in mm (opaque): dithered by `decayfab_dither` (then it also holds the sampler's
 * report and the point density it sampled for) or given by the host (`decayfab_points_new`).
 */
typedef struct decayfab_points decayfab_points;

/**
 * A target shape: an outer ring and hole rings, in mm (opaque).
 */
typedef struct decayfab_shape decayfab_shape;

/**
 * A toolpath: layers of extrusion and travel moves in mm with its metrics (opaque).
 * Immutable once created.
 */
typedef struct decayfab_toolpath decayfab_toolpath;

/**
 * An Euler tour of a pattern graph with its metrics (opaque): closed circuits in print order,
 * one per connected component. Immutable once created.
 */
typedef struct decayfab_tour decayfab_tour;

/**
 * Options of `decayfab_align`. Fill with `decayfab_align_options_default`.
 */
typedef struct decayfab_align_options {
    /**
     * sizeof(decayfab_align_options).
     */
    uint32_t struct_size;
    /**
     * Relocation + flip rounds, 0 to 10000 (default 30).
     */
    uint32_t iterations;
    /**
     * 1: flip edges after each relocation when that lowers the deviation (default); 0: no flips.
     */
    uint32_t flips;
    /**
     * `DECAYFAB_RELOCATION_*` spacing term (default spacing-weighted).
     */
    uint32_t rule;
    /**
     * Bins of the deviation histograms over [0°, 45°], 1 to 4096 (default 9: 5° bins).
     */
    uint32_t histogram_bins;
    /**
     * `DECAYFAB_SPACING_*`: where the target spacing comes from (default AUTO: the material if
     * given, else the spacing the mesh was triangulated to).
     */
    uint32_t spacing;
    /**
     * `DECAYFAB_MESH_KIND_*` the material spacing is for (default quad).
     */
    uint32_t mesh_kind;
    /**
     * `DECAYFAB_FIELD_AS_IS` or `DECAYFAB_FIELD_SMOOTH` (default smooth).
     */
    uint32_t field_smoothing;
    /**
     * With smoothing: `DECAYFAB_CROSS_BOUNDARY_*` (default off).
     */
    uint32_t smooth_boundary;
    /**
     * With smoothing: solver iteration limit, ≥ 1 (default 10000).
     */
    uint32_t smooth_max_iterations;
    /**
     * Step λ in (0, 1] (default 0.5).
     */
    double lambda;
    /**
     * Collinearity weight α at the first iteration, in [0, 1]; falls to 0 by mid-run (default 0.3).
     */
    double alpha_start;
    /**
     * Spacing weight β during the first half, in [0, 1], α + β ≤ 1 (default 0.2).
     */
    double beta_start;
    /**
     * Spacing weight β at the last iteration, in [0, 1] (default 0.2).
     */
    double beta_end;
    /**
     * Least drop of the deviation for a flip, degrees in [0, 45] (default 0.5).
     */
    double flip_min_gain_deg;
    /**
     * A flip may not create an edge longer than both the old edge and this many target
     * spacings, in [1, 100] (default √2).
     */
    double flip_max_length;
    /**
     * Triangle quality floor 4√3·A / Σℓ² in [0, 1) that no move or flip may go below unless a
     * triangle was lower already (default 0.1).
     */
    double min_quality;
    /**
     * The spacing with `DECAYFAB_SPACING_CONSTANT`, mm (> 0; default 0 = unset).
     */
    double spacing_mm;
    /**
     * With smoothing: edge weight ≥ 0 (default 1).
     */
    double smooth_smoothness;
    /**
     * With smoothing: data weight ≥ 0 (default 0.1).
     */
    double smooth_data_weight;
    /**
     * With smoothing and `DECAYFAB_CROSS_BOUNDARY_SOFT`: boundary weight > 0 (default 1).
     */
    double smooth_boundary_weight;
    /**
     * With smoothing: angle added to the boundary tangent, degrees (default 0).
     */
    double smooth_boundary_offset_deg;
    /**
     * With smoothing: solver tolerance in [1e-15, 1) (default 1e-8).
     */
    double smooth_tolerance;
    /**
     * 1: lattice remeshing before the iterations — interior vertices replaced by the nodes of a
     * field-aligned square lattice at the target spacing (the vertex count changes); default 0.
     */
    uint32_t remesh;
    /**
     * Position-field smoothing sweeps of the lattice remeshing, 0 to 10000 (default 4).
     */
    uint32_t position_sweeps;
} decayfab_align_options;

/**
 * Progress and cancellation: called on the calling thread with the fraction of the work done
 * (0 to 1, non-decreasing); return 0 to go on, non-zero to cancel (the function then returns
 * `DECAYFAB_ERROR_CANCELLED` and writes no output). The pointer and `user_data` must stay
 * valid until the call that received them returns. NULL means no reporting.
 */
typedef int32_t (*decayfab_progress_fn)(void *user_data, double fraction);

/**
 * Edge statistics of a triangle mesh against the field and the target spacing (part of
 * `decayfab_align_report`). Deviations δ are degrees in [0, 45]: 0 along an arm of the cross.
 * This struct never grows (it is embedded twice in the report); new statistics are added at
 * the end of `decayfab_align_report`.
 */
typedef struct decayfab_edge_stats {
    /**
     * Edges counted.
     */
    size_t edges;
    /**
     * Mean δ over all edges, degrees (random directions: 22.5; an aligned triangle mesh still
     * has a third of its edges diagonal: 15).
     */
    double mean_deviation_deg;
    /**
     * Length-weighted mean δ, degrees.
     */
    double length_weighted_mean_deviation_deg;
    /**
     * Mean over triangles of the mean δ of their two best-aligned edges, degrees (the quad
     * sides to be: 0 when perfectly aligned).
     */
    double mean_two_best_deviation_deg;
    /**
     * Fraction of edges with δ < 10°.
     */
    double fraction_below_10_deg;
    /**
     * Mean |length / target spacing − 1| over all edges.
     */
    double spacing_error;
    /**
     * The same over edges with δ ≤ 22.5° only (diagonals excluded).
     */
    double spacing_error_arms;
} decayfab_edge_stats;

/**
 * What `decayfab_align` did; read it through `decayfab_mesh_align_report`. Fields may be added
 * at the end in later versions: read only what `struct_size` covers.
 */
typedef struct decayfab_align_report {
    /**
     * sizeof(decayfab_align_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * Bins of each histogram (`decayfab_mesh_align_histogram`).
     */
    uint32_t histogram_bins;
    /**
     * Iterations run.
     */
    size_t iterations;
    /**
     * Edge flips made.
     */
    size_t flips;
    /**
     * Vertex moves dropped because every shortened step would invert or degrade a triangle.
     */
    size_t moves_rejected;
    /**
     * Vertex moves applied at less than full length.
     */
    size_t moves_shortened;
    /**
     * Boundary vertices held fixed (shape corners, turning points, off-shape vertices).
     */
    size_t fixed_vertices;
    /**
     * Singularities of the field aligned to (`decayfab_mesh_align_singularities`).
     */
    size_t singularity_count;
    /**
     * The input mesh's edges.
     */
    struct decayfab_edge_stats before;
    /**
     * The output mesh's edges.
     */
    struct decayfab_edge_stats after;
} decayfab_align_report;

/**
 * Options of `decayfab_dither`. Fill with `decayfab_dither_options_default`, then change fields.
 */
typedef struct decayfab_dither_options {
    /**
     * sizeof(decayfab_dither_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_DITHER_*` sampler (default LBG).
     */
    uint32_t method;
    /**
     * `DECAYFAB_MESH_KIND_*`: which mesh the points are for; fixes n(x) from L(x) (default quad).
     */
    uint32_t mesh_kind;
    /**
     * `DECAYFAB_COUNT_*`: how many points (default from spacing).
     */
    uint32_t count_mode;
    /**
     * Seed of the random stream (ChaCha8); same inputs and seed give the same points (default 0).
     */
    uint64_t seed;
    /**
     * Points to make with `DECAYFAB_COUNT_POINTS`, 1 to DECAYFAB_DITHER_MAX_POINTS (default 1000).
     */
    size_t point_count;
    /**
     * Bead path length with `DECAYFAB_COUNT_MATERIAL_BUDGET`, mm (> 0; default 10000).
     */
    double material_budget_mm;
    /**
     * Least distance of a point from the boundary as a fraction of the local point spacing,
     * in [0, 0.9] (default 0.3).
     */
    double boundary_clearance;
    /**
     * LBG hysteresis at iteration 0, in (0, 2) (default 0.4).
     */
    double lbg_hysteresis;
    /**
     * Added to the LBG hysteresis every iteration, in [0, 1] (default 0.02).
     */
    double lbg_hysteresis_step;
    /**
     * Cap on LBG split/remove iterations, 1 to 100000 (default 60).
     */
    uint32_t lbg_max_iterations;
    /**
     * Weighted Lloyd iterations, 1 to 100000 (default 50).
     */
    uint32_t lloyd_iterations;
    /**
     * Poisson disk: candidate attempts per active point, 1 to 100000 (default 30).
     */
    uint32_t poisson_attempts;
    /**
     * Floyd–Steinberg raster pitch, mm (> 0), or 0 for the densest point spacing (the default).
     */
    double fs_pitch_mm;
    /**
     * Floyd–Steinberg: seeded offset of each point within ±jitter·pitch/2 per axis, in [0, 1]
     * (default 0).
     */
    double fs_jitter;
} decayfab_dither_options;

/**
 * What `decayfab_dither` did; read it through `decayfab_points_dither_report`. Fields may be
 * added at the end in later versions: read only the fields that `struct_size` covers.
 */
typedef struct decayfab_dither_report {
    /**
     * sizeof(decayfab_dither_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * The `DECAYFAB_DITHER_*` sampler used.
     */
    uint32_t method;
    /**
     * The `DECAYFAB_MESH_KIND_*` that fixed n(x).
     */
    uint32_t mesh_kind;
    /**
     * 1 if the sampler converged (LBG: no cell split or removed any more; others: always 1),
     * 0 if it stopped at its iteration cap.
     */
    uint32_t converged;
    /**
     * ∫n dA over the shape: the number of points the density asks for (not rounded).
     */
    double target_count;
    /**
     * The count the sampler aimed at: `point_count` with `DECAYFAB_COUNT_POINTS`, else
     * round(target_count).
     */
    size_t requested_count;
    /**
     * Points made.
     */
    size_t achieved_count;
    /**
     * Iterations run (LBG rounds plus relaxation, Lloyd rounds, Poisson reruns, 1 for FS).
     */
    size_t iterations;
    /**
     * Factor applied to L(x) by the count mode (1 for `DECAYFAB_COUNT_FROM_SPACING`).
     */
    double length_scale;
} decayfab_dither_report;

/**
 * Options of the SVG preview. Fill with `decayfab_svg_options_default`.
 */
typedef struct decayfab_svg_options {
    /**
     * sizeof(decayfab_svg_options).
     */
    uint32_t struct_size;
    /**
     * 1 (default): draw travel moves dashed; 0: hide them.
     */
    uint32_t show_travel;
    /**
     * 1 (default): mark the first point with a circle; 0: no marker.
     */
    uint32_t start_marker;
    /**
     * Stroke of the top layer's extrusion, mm, > 0 (default 0.5).
     */
    double stroke_width_mm;
    /**
     * A direction arrow every this many mm of extrusion, > 0; 0 (default) = no arrows.
     */
    double arrow_spacing_mm;
    /**
     * Margin around the drawing, mm, ≥ 0 (default 5).
     */
    double margin_mm;
} decayfab_svg_options;

/**
 * Options of the G-code export. Fill with `decayfab_gcode_options_default`. Feed rates are
 * the toolpath's speeds (decayfab_toolpath_options speed_mm_s and travel_speed_mm_s, times 60
 * for mm/min), so that the G-code and the toolpath's print time agree.
 */
typedef struct decayfab_gcode_options {
    /**
     * sizeof(decayfab_gcode_options).
     */
    uint32_t struct_size;
    /**
     * Decimals of X, Y, Z, 0 to 9 (default 3 = 1 µm).
     */
    uint32_t decimals;
    /**
     * 1 (default): write the comment header with metrics and settings; 0: none.
     */
    uint32_t header;
    /**
     * Command line that starts extrusion, UTF-8, NUL-terminated, one non-empty line;
     * NULL (default) = "M106" (a pneumatic valve on the fan output). Read during the call only.
     */
    const char *extrude_on;
    /**
     * Command line that stops extrusion; NULL (default) = "M107". Read during the call only.
     */
    const char *extrude_off;
} decayfab_gcode_options;

/**
 * Parameters of the gradient and isoline fields of a map. Fill with
 * `decayfab_gradient_options_default`.
 */
typedef struct decayfab_gradient_options {
    /**
     * sizeof(decayfab_gradient_options).
     */
    uint32_t struct_size;
    /**
     * Central-difference step h, mm (> 0; default 0.5).
     */
    double step_mm;
    /**
     * Gradient floor g0, 1/mm (> 0; default 1e-6): the confidence ramps from 0 at |∇ρ| ≤ g0
     * to 1 at |∇ρ| ≥ 2·g0; where it is 0 the angle falls back to 0° (gradient) or 90° (isoline).
     */
    double gradient_floor_per_mm;
} decayfab_gradient_options;

/**
 * A user plane stress function: writes σxx, σyy, σxy (any consistent unit) at (x, y) mm to
 * `out_stress[0]`, `[1]`, `[2]`. Entries it leaves unwritten read as NaN (confidence 0).
 */
typedef void (*decayfab_stress_fn)(void *user_data, double x_mm, double y_mm, double *out_stress);

/**
 * Options of the smoothed cross field (`decayfab_field_new_smoothed`). Fill with
 * `decayfab_cross_field_options_default`.
 */
typedef struct decayfab_cross_field_options {
    /**
     * sizeof(decayfab_cross_field_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_CROSS_BOUNDARY_*` (default off: the field is the designer's intent).
     */
    uint32_t boundary;
    /**
     * Conjugate-gradient iteration limit, ≥ 1 (default 10000); not converging is not an error.
     */
    uint32_t max_iterations;
    /**
     * Edge weight s ≥ 0 (default 1).
     */
    double smoothness;
    /**
     * Data weight multiplying the field's confidence, ≥ 0 (default 0.1: about 3 edges of smoothing).
     */
    double data_weight;
    /**
     * Weight of the boundary direction with `DECAYFAB_CROSS_BOUNDARY_SOFT`, > 0 (default 1).
     */
    double boundary_weight;
    /**
     * Angle added to the boundary tangent before aligning, degrees (default 0; 45 makes the
     * medial-graph strands run along the boundary).
     */
    double boundary_offset_deg;
    /**
     * Relative residual at which the solver stops, in [1e-15, 1) (default 1e-8).
     */
    double tolerance;
} decayfab_cross_field_options;

/**
 * What `decayfab_field_new_smoothed` did; read it through `decayfab_field_cross_report`.
 * Fields may be added at the end in later versions: read only what `struct_size` covers.
 */
typedef struct decayfab_cross_field_report {
    /**
     * sizeof(decayfab_cross_field_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * 1 if the residual reached the tolerance within max_iterations.
     */
    uint32_t converged;
    /**
     * Conjugate-gradient iterations run.
     */
    uint32_t iterations;
    /**
     * Final relative residual.
     */
    double residual;
    /**
     * Faces of non-zero index (see `decayfab_field_singularities`).
     */
    size_t singularity_count;
} decayfab_cross_field_report;

/**
 * Options of the dual graph. Fill with `decayfab_dual_options_default`.
 */
typedef struct decayfab_dual_options {
    /**
     * sizeof(decayfab_dual_options).
     */
    uint32_t struct_size;
    /**
     * 1 (default): faces left with odd degree after boundary pairing are fixed by doubling dual
     * edges (the tour deposits there twice); 0: such faces are an error.
     */
    uint32_t duplicate_edges;
} decayfab_dual_options;

/**
 * What `decayfab_graph_validate` found. Set `struct_size` = sizeof(decayfab_graph_report)
 * before the call; the library fills the rest.
 */
typedef struct decayfab_graph_report {
    /**
     * sizeof(decayfab_graph_report), set by the caller.
     */
    uint32_t struct_size;
    /**
     * 1 when every vertex has even degree and the edges form one component (a single closed
     * tour exists), else 0.
     */
    uint32_t eulerian;
    /**
     * 1 when the edges form at most one component, else 0.
     */
    uint32_t connected;
    /**
     * 1 when every degree is even (a closed tour per component exists), else 0.
     */
    uint32_t even_degrees;
    /**
     * Vertices.
     */
    uint64_t vertices;
    /**
     * Edges.
     */
    uint64_t edges;
    /**
     * Connected components with edges (vertices of degree 0 are not counted).
     */
    uint64_t components;
    /**
     * Vertices of odd degree.
     */
    uint64_t odd_vertices;
    /**
     * Vertices of degree 0.
     */
    uint64_t isolated_vertices;
    /**
     * Largest vertex degree (tours accept at most 12).
     */
    uint64_t max_degree;
    /**
     * Sum of the edge lengths, mm.
     */
    double length_mm;
} decayfab_graph_report;

/**
 * Distance profile of a point or line source. Fill with `decayfab_radial_profile_default`.
 */
typedef struct decayfab_radial_profile {
    /**
     * sizeof(decayfab_radial_profile).
     */
    uint32_t struct_size;
    /**
     * One of `DECAYFAB_FALLOFF_*` (default smoothstep).
     */
    uint32_t falloff;
    /**
     * Radius of influence, mm (> 0; default 10).
     */
    double radius_mm;
    /**
     * ρ at distance 0, in [0, 1] (default 1).
     */
    double peak;
    /**
     * ρ at and beyond the radius, in [0, 1] (default 0).
     */
    double floor;
} decayfab_radial_profile;

/**
 * Parameters of the gyroid source (the paper's Fig. 3c). Fill with `decayfab_gyroid_options_default`.
 */
typedef struct decayfab_gyroid_options {
    /**
     * sizeof(decayfab_gyroid_options).
     */
    uint32_t struct_size;
    /**
     * Spatial period, mm (> 0; default 20).
     */
    double period_mm;
    /**
     * Height of the slice through the 3-D gyroid, mm (default 0).
     */
    double z_mm;
    /**
     * Position of the pattern's origin, mm (default 0, 0).
     */
    double phase_x_mm;
    double phase_y_mm;
    /**
     * Counter-clockwise rotation about the origin, degrees (default 0).
     */
    double rotation_deg;
} decayfab_gyroid_options;

/**
 * How an image becomes a map. Grey is Rec. 709 luma (0.2126 R + 0.7152 G + 0.0722 B) of the
 * decoded values scaled to [0, 1]; sampling is bilinear; row 0 is the top (max y) of the
 * rectangle. Fill with `decayfab_image_options_default`.
 */
typedef struct decayfab_image_options {
    /**
     * sizeof(decayfab_image_options).
     */
    uint32_t struct_size;
    /**
     * 1: ρ = 1 − grey; 0: ρ = grey (default 0).
     */
    uint32_t invert;
    /**
     * `DECAYFAB_OUTSIDE_*` (default clamp to edge).
     */
    uint32_t outside;
    /**
     * `DECAYFAB_ALPHA_*` (default ignore).
     */
    uint32_t alpha;
    /**
     * ρ outside the rectangle with `DECAYFAB_OUTSIDE_FILL`, in [0, 1] (used as is, not inverted).
     */
    double outside_fill;
    /**
     * Background grey in [0, 1] with `DECAYFAB_ALPHA_OVER_BACKGROUND`.
     */
    double alpha_background;
} decayfab_image_options;

/**
 * A user density function: returns ρ at (x, y) mm; values are clamped to [0, 1], NaN reads 0.
 */
typedef double (*decayfab_density_fn)(void *user_data, double x_mm, double y_mm);

/**
 * What `decayfab_mesh_validate` found (counts of the mesh). Fields may be added at the end in
 * later versions: read only the fields that `struct_size` covers.
 */
typedef struct decayfab_mesh_report {
    /**
     * sizeof(decayfab_mesh_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * V − E + F (= components − holes for a planar mesh).
     */
    int32_t euler_characteristic;
    size_t vertices;
    size_t edges;
    size_t faces;
    /**
     * 2 × edges.
     */
    size_t half_edges;
    size_t boundary_edges;
    size_t boundary_vertices;
    size_t boundary_loops;
    /**
     * Connected components (through edges).
     */
    size_t components;
    /**
     * Boundary loops − components.
     */
    size_t holes;
    /**
     * The largest face degree (0 without faces).
     */
    size_t max_face_degree;
} decayfab_mesh_report;

/**
 * Options of the `decayfab_metric_measure_*` functions. Fill with
 * `decayfab_metric_options_default` (central differences, the image's own pitch, no noise floor).
 */
typedef struct decayfab_metric_options {
    /**
     * sizeof(decayfab_metric_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_DERIVATIVE_*` (default central differences).
     */
    uint32_t derivative;
    /**
     * σ of `DECAYFAB_DERIVATIVE_GAUSSIAN`, mm (> 0; default 1; read only with that operator).
     */
    double derivative_sigma_mm;
    /**
     * Resample to this pitch (mm/px, > 0) by area averaging first; 0 = as given (default).
     */
    double mm_per_px;
    /**
     * 1: correct for the noise floor measured on the flat patch below; 0: no correction (default).
     */
    uint32_t use_noise_patch;
    /**
     * The flat patch, mm, in the image's frame (inside the image; read only when
     * `use_noise_patch` is 1): lower-left corner, width and height (> 0).
     */
    double noise_min_x;
    double noise_min_y;
    double noise_width_mm;
    double noise_height_mm;
} decayfab_metric_options;

/**
 * One measurement of the dissociation metric, written by the `decayfab_metric_measure_*`
 * functions. Set `struct_size` = sizeof(decayfab_measurement) before the call.
 *
 * With g the grey image, p the pitch, A = pixels · p² the region's area and ḡ its mean grey:
 * m = Σ|∇g|²·p² ≈ ∫|∇g|² dA; V = ∫(g − ḡ)² dA; m̃ = m / V. With a noise patch, the patch's
 * gradient energy per area ê and variance v̂ are subtracted: m = m_raw − ê·A,
 * V = V_raw − v̂·A (a corrected value ≤ 0 means no signal above the noise).
 */
typedef struct decayfab_measurement {
    /**
     * sizeof(decayfab_measurement), set by the caller.
     */
    uint32_t struct_size;
    /**
     * 1 if the noise-floor fields hold a measurement (a noise patch was given), else 0.
     */
    uint32_t has_noise_floor;
    /**
     * m, noise-corrected (dimensionless for g in [0, 1]: grey² · mm⁻² · mm²).
     */
    double m;
    /**
     * m / A, mm⁻².
     */
    double m_per_area;
    /**
     * m̃ = m / V, mm⁻² (gain- and offset-invariant; k² for a sinusoid); NaN when V = 0.
     */
    double m_tilde;
    /**
     * m before the noise correction.
     */
    double m_raw;
    /**
     * m_raw / A, mm⁻².
     */
    double m_per_area_raw;
    /**
     * m_raw / V_raw, mm⁻²; NaN when V_raw = 0.
     */
    double m_tilde_raw;
    /**
     * V = ∫(g − ḡ)² dA, noise-corrected, mm².
     */
    double variance_integral_mm2;
    /**
     * V_raw, mm².
     */
    double variance_integral_raw_mm2;
    /**
     * ḡ, the region's mean grey.
     */
    double mean_grey;
    /**
     * A, mm².
     */
    double area_mm2;
    /**
     * Pixels in the region.
     */
    uint64_t pixel_count;
    /**
     * Pitch the metric was computed at, mm/px.
     */
    double mm_per_px;
    /**
     * ê, mean |∇g|² over the noise patch, mm⁻² (0 without a patch).
     */
    double noise_gradient_energy_per_area;
    /**
     * v̂, the grey variance over the noise patch (0 without a patch).
     */
    double noise_variance;
    /**
     * Pixels in the noise patch (0 without a patch).
     */
    uint64_t noise_pixel_count;
} decayfab_measurement;

/**
 * Options of the decay fit, CSV and plots. Fill with `decayfab_decay_options_default`.
 */
typedef struct decayfab_decay_options {
    /**
     * sizeof(decayfab_decay_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_FIT_*` (default through the origin).
     */
    uint32_t fit;
    /**
     * `DECAYFAB_QUANTITY_*`: what the values are (CSV header; default m̃).
     */
    uint32_t quantity;
} decayfab_decay_options;

/**
 * The fitted exponential q(t)/q(t₀) = e^{a − λ(t − t₀)}. Set `struct_size` before the call.
 */
typedef struct decayfab_exponential_fit {
    /**
     * sizeof(decayfab_exponential_fit), set by the caller.
     */
    uint32_t struct_size;
    /**
     * The `DECAYFAB_FIT_*` model fitted.
     */
    uint32_t model;
    /**
     * λ, 1/s (positive = decaying).
     */
    double rate_per_s;
    /**
     * ln 2 / λ, s; +infinity when λ ≤ 0.
     */
    double half_life_s;
    /**
     * a (0 for `DECAYFAB_FIT_THROUGH_ORIGIN`).
     */
    double ln_intercept;
    /**
     * Coefficient of determination of the fit on ln(q/q₀).
     */
    double r_squared;
} decayfab_exponential_fit;

/**
 * Options of the decay plots (the paper's Fig. 3(e)). Fill with `decayfab_plot_options_default`.
 */
typedef struct decayfab_plot_options {
    /**
     * sizeof(decayfab_plot_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_TIME_UNIT_*` (default hours).
     */
    uint32_t time_unit;
    /**
     * 1: draw the fitted exponentials (default); 0: points only.
     */
    uint32_t show_fit;
    /**
     * Panel size, mm, each in [20, 1000] (default 110 × 80).
     */
    double panel_width_mm;
    double panel_height_mm;
    /**
     * PNG resolution, pixels per mm, in [1, 20] (default 5).
     */
    double png_px_per_mm;
    /**
     * The panel's title (UTF-8, borrowed for the call), or NULL for none (default).
     */
    const char *title;
    /**
     * The y-axis label (UTF-8, borrowed for the call), or NULL for "m̃(t) / m̃(t₀)" (default).
     */
    const char *y_label;
} decayfab_plot_options;

/**
 * Options of the synthetic deposition renderer. Fill with `decayfab_render_options_default`
 * (0.25 mm/px, 0.5 mm beads, 2 layers, film 0.85, beads 0.15 at opacity 0.6 per pass, black
 * substrate, film over the whole region, no noise). The bead width and optics are assumptions.
 */
typedef struct decayfab_render_options {
    /**
     * sizeof(decayfab_render_options).
     */
    uint32_t struct_size;
    /**
     * Passes per polyline, ≥ 1 (ignored by `decayfab_render_toolpath`, which renders the
     * toolpath's own layers).
     */
    uint32_t layers;
    /**
     * Pitch of the image, mm/px (> 0).
     */
    double mm_per_px;
    /**
     * Bead width, mm (> 0).
     */
    double bead_width_mm;
    /**
     * Grey of the bare film, of an opaque bead and outside the film, each in [0, 1].
     */
    double film_grey;
    double bead_grey;
    double background_grey;
    /**
     * Opacity of one pass, in [0, 1].
     */
    double bead_opacity;
    /**
     * Standard deviation of added Gaussian noise (grey units, ≥ 0; 0 = none) and its seed.
     */
    double noise_sigma;
    uint64_t seed;
    /**
     * 1: the film covers only the rectangle below; 0: the whole region (default).
     */
    uint32_t use_film_rect;
    /**
     * The film rectangle, mm: lower-left corner, width and height (> 0).
     */
    double film_min_x;
    double film_min_y;
    double film_width_mm;
    double film_height_mm;
} decayfab_render_options;

/**
 * Options of `decayfab_pipeline_run`: the main knobs of every stage. Fill with
 * `decayfab_pipeline_options_default` (or `decayfab_sample_pipeline_options`). Lengths mm,
 * speeds mm/s; the fields not listed keep each stage's documented defaults.
 */
typedef struct decayfab_pipeline_options {
    /**
     * sizeof(decayfab_pipeline_options).
     */
    uint32_t struct_size;
    /**
     * DECAYFAB_PATTERN_MEDIAL (default) or DECAYFAB_PATTERN_DUAL; also picks the dithering mesh
     * kind that gives the bead spacing.
     */
    uint32_t pattern;
    /**
     * One of `DECAYFAB_DITHER_*` (default LBG).
     */
    uint32_t dither_method;
    /**
     * 1 (default): align the triangle mesh to the field before pairing; 0: skip alignment.
     */
    uint32_t align;
    /**
     * One of `DECAYFAB_QUAD_*` (default MATCHING).
     */
    uint32_t quad_method;
    /**
     * One of the `DECAYFAB_TOUR_*` algorithms (default DECAYFAB_TOUR_STRAIGHT_MST).
     */
    uint32_t tour_algorithm;
    /**
     * Reruns allowed to hit pattern_length_mm, 1 to 50 (default 5).
     */
    uint32_t budget_iterations;
    /**
     * Toolpath layers, 1 to 10000 (default 2).
     */
    uint32_t layers;
    /**
     * 1: odd layers run backwards; 0 (default).
     */
    uint32_t alternate_direction;
    /**
     * One of `DECAYFAB_EXTRA_PASS_*` (default NONE; the paper's samples use BOUNDING_BOX).
     */
    uint32_t extra_pass;
    /**
     * Seed of every random choice of the dithering (default 0); same seed, same result.
     */
    uint64_t dither_seed;
    /**
     * Pattern length to hit, one layer, extra pass excluded, > 0; 0 (default) = whatever the
     * material's spacing range gives (no budget loop).
     */
    double pattern_length_mm;
    /**
     * Relative tolerance on pattern_length_mm, 1e-6 to 1 (default 0.02).
     */
    double budget_tolerance;
    /**
     * Cell side of the fidelity measurement, > 0 (default 10).
     */
    double fidelity_cell_mm;
    /**
     * Layer height, > 0 (default 1).
     */
    double layer_height_mm;
    /**
     * Nozzle height of the first layer, ≥ 0 (default 1).
     */
    double nozzle_height_mm;
    /**
     * Corner smoothing tolerance, ≥ 0; 0 (default) = off.
     */
    double smoothing_tolerance_mm;
    /**
     * Resampling step, > 0; 0 (default) = off.
     */
    double step_mm;
    /**
     * Longest segment after resampling, > 0; 0 (default) = off.
     */
    double max_segment_mm;
    /**
     * Print speed, > 0 (default 83.33 mm/s).
     */
    double speed_mm_s;
    /**
     * Travel speed, > 0 (default = the print speed).
     */
    double travel_speed_mm_s;
    /**
     * Extruder pressure, PSI, ≥ 0 (default 40; recorded for the exports).
     */
    double pressure_psi;
} decayfab_pipeline_options;

/**
 * The numbers of one pipeline run. Set `struct_size` = sizeof(decayfab_pipeline_metrics)
 * before calling `decayfab_pipeline_result_metrics`. Lengths mm, angles degrees, time s.
 */
typedef struct decayfab_pipeline_metrics {
    /**
     * sizeof(decayfab_pipeline_metrics), set by the caller.
     */
    uint32_t struct_size;
    /**
     * The pattern kind used (DECAYFAB_PATTERN_*).
     */
    uint32_t pattern;
    /**
     * Dithered points.
     */
    uint64_t points;
    /**
     * Triangles of the triangle mesh.
     */
    uint64_t triangles;
    /**
     * Triangles the quadrangulation paired: those of the aligned mesh, which lattice alignment
     * remeshes, so this can differ from `triangles`; equals 2 · quads + leftover_triangles.
     */
    uint64_t quad_input_triangles;
    /**
     * Quads made by pairing triangles.
     */
    uint64_t quads;
    /**
     * Triangles left unpaired.
     */
    uint64_t leftover_triangles;
    /**
     * Pattern graph vertices and edges.
     */
    uint64_t graph_vertices;
    uint64_t graph_edges;
    /**
     * Self-crossings of the tour.
     */
    uint64_t self_crossings;
    /**
     * Travel jumps between tour circuits (0: one continuous stroke per layer).
     */
    uint64_t jumps;
    /**
     * Toolpath points (all layers).
     */
    uint64_t toolpath_points;
    /**
     * Runs of the budget loop (1 without a length target).
     */
    uint64_t budget_runs;
    /**
     * Edge flips of the alignment (0 when alignment was off).
     */
    uint64_t alignment_flips;
    /**
     * Cells compared by the fidelity measurement.
     */
    uint64_t fidelity_cells;
    /**
     * 2 · quads / quad_input_triangles: the share of triangles merged into quads.
     */
    double quad_merged_share;
    /**
     * Mean and minimum quad quality η (NaN when no quads).
     */
    double quad_quality_mean;
    double quad_quality_min;
    /**
     * Tour turns: mean, largest, the lower bound LB on the mean, and the gap mean − LB.
     */
    double average_turn_deg;
    double max_turn_deg;
    double lower_bound_deg;
    double gap_deg;
    /**
     * Pattern length of one layer (the tour).
     */
    double pattern_length_mm;
    /**
     * The asked pattern length (0 when none was asked).
     */
    double pattern_length_target_mm;
    /**
     * (pattern − target) / target (NaN when no target was asked).
     */
    double pattern_length_error;
    /**
     * Fidelity of the pattern to the material density at fidelity_cell_mm cells: relative L1
     * error, largest cell error (1/mm) and Pearson r.
     */
    double fidelity_cell_mm;
    double fidelity_relative_l1;
    double fidelity_max_abs_error;
    double fidelity_pearson_r;
    /**
     * Length-weighted mean angle deviation δ of the pattern from the field.
     */
    double alignment_error_deg;
    /**
     * Mean δ of the two best-aligned edges per triangle before and after alignment (NaN when
     * alignment was off).
     */
    double alignment_before_deg;
    double alignment_after_deg;
    /**
     * Extruded length of the toolpath (pattern and pass, all layers).
     */
    double toolpath_extruded_mm;
    /**
     * Travel length of the toolpath.
     */
    double toolpath_travel_mm;
    /**
     * Print time of the toolpath.
     */
    double print_time_s;
} decayfab_pipeline_metrics;

/**
 * Options of `decayfab_quadrangulate`. Fill with `decayfab_quad_options_default`.
 */
typedef struct decayfab_quad_options {
    /**
     * sizeof(decayfab_quad_options).
     */
    uint32_t struct_size;
    /**
     * `DECAYFAB_QUAD_*` pairing method (default matching).
     */
    uint32_t method;
    /**
     * Matching only: 1 makes the number of quads maximum (default); 0 keeps the weight
     * guarantee (at least half the maximum weight) instead.
     */
    uint32_t max_cardinality;
    /**
     * Matching only: longest weight-raising exchange, in pairs, 0 (off) to 16 (default 4; the
     * cost grows about 2^pairs per triangle).
     */
    uint32_t exchange_pairs;
    /**
     * Weight of the diagonal's deviation in the matching weight η + delta_weight · δ/45°, in
     * [0, 100] (default 2). Ignored by greedy.
     */
    double delta_weight;
    /**
     * Smallest quad quality η accepted for a pair, in [0, 1) (default 0: any strictly convex quad).
     */
    double min_quality;
} decayfab_quad_options;

/**
 * What `decayfab_quadrangulate` did; read it through `decayfab_mesh_quad_report`. Angles in
 * degrees. Fields may be added at the end in later versions: read only what `struct_size` covers.
 */
typedef struct decayfab_quad_report {
    /**
     * sizeof(decayfab_quad_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * The `DECAYFAB_QUAD_*` method used.
     */
    uint32_t method;
    /**
     * Triangles in the input.
     */
    size_t input_triangles;
    /**
     * Input faces that were not triangles (kept unchanged).
     */
    size_t other_faces;
    /**
     * Interior edges whose removal gives a strictly convex quad with η ≥ min_quality.
     */
    size_t candidates;
    /**
     * Quads made (= edges removed).
     */
    size_t quads;
    /**
     * Triangles left unpaired (input_triangles − 2·quads); 0 means an all-quad result.
     */
    size_t leftover_triangles;
    /**
     * Matching: augmenting paths applied (0 for greedy).
     */
    size_t augmentations;
    /**
     * Matching: weight-raising exchanges applied.
     */
    size_t exchanges;
    /**
     * Share of the triangles merged into quads, 2·quads / input_triangles (1 without triangles).
     */
    double merged_share;
    /**
     * Mean quad quality η = 1 − max |90° − corner| / 90° over the quads made (NaN without quads).
     */
    double quality_mean;
    /**
     * Least quad quality η (NaN without quads).
     */
    double quality_min;
    /**
     * Mean deviation of the removed diagonals from the field (45 = perfectly diagonal; NaN
     * without quads).
     */
    double removed_delta_mean_deg;
    /**
     * Mean deviation over all edges of the output mesh (0 = along the field).
     */
    double edge_delta_mean_deg;
    /**
     * Largest deviation over all edges of the output mesh.
     */
    double edge_delta_max_deg;
} decayfab_quad_report;

/**
 * Options of `decayfab_toolpath_new`. Lengths mm, speeds mm/s. Fill with
 * `decayfab_toolpath_options_default`.
 */
typedef struct decayfab_toolpath_options {
    /**
     * sizeof(decayfab_toolpath_options).
     */
    uint32_t struct_size;
    /**
     * Number of layers, 1 to 10000 (default 2, as the paper prints).
     */
    uint32_t layers;
    /**
     * Layer height, > 0 (default 1).
     */
    double layer_height_mm;
    /**
     * Nozzle height of the first layer above the bed, ≥ 0 (default 1); layer i is at
     * nozzle_height_mm + i · layer_height_mm.
     */
    double nozzle_height_mm;
    /**
     * 1: odd layers run every loop backwards (same seams); 0 (default): all layers alike.
     */
    uint32_t alternate_direction;
    /**
     * One of `DECAYFAB_EXTRA_PASS_*` (default DECAYFAB_EXTRA_PASS_NONE).
     */
    uint32_t extra_pass;
    /**
     * 1: start at the tour vertex nearest (start_x_mm, start_y_mm); 0 (default): nearest the
     * shape's bounding-box minimum corner.
     */
    uint32_t use_start_point;
    /**
     * Start point, read when use_start_point is 1 (finite).
     */
    double start_x_mm;
    double start_y_mm;
    /**
     * Corner smoothing tolerance (largest distance of a fillet from the corner path), ≥ 0;
     * 0 (default) = off.
     */
    double smoothing_tolerance_mm;
    /**
     * Resampling: a point at every multiple of this arc length (corners kept), > 0; 0 (default) = off.
     */
    double step_mm;
    /**
     * Resampling: longest segment, > 0; 0 (default) = off.
     */
    double max_segment_mm;
    /**
     * Print speed, > 0 (default 83.33 mm/s = 5 m/min, the paper's robot setting).
     */
    double speed_mm_s;
    /**
     * Travel speed, > 0 (default = the print speed).
     */
    double travel_speed_mm_s;
    /**
     * Extruder pressure in PSI, ≥ 0 (default 40); recorded for the exports only.
     */
    double pressure_psi;
} decayfab_toolpath_options;

/**
 * Measurements of a toolpath over all layers. Set `struct_size` =
 * sizeof(decayfab_toolpath_metrics) before calling `decayfab_toolpath_metrics_get`.
 * Lengths mm, times s, angles degrees.
 */
typedef struct decayfab_toolpath_metrics {
    /**
     * sizeof(decayfab_toolpath_metrics), set by the caller.
     */
    uint32_t struct_size;
    /**
     * Layers.
     */
    uint32_t layers;
    /**
     * Segments (extrusion and travel).
     */
    uint64_t segment_count;
    uint64_t extrusion_segment_count;
    uint64_t travel_segment_count;
    /**
     * Points (as decayfab_toolpath_point_count).
     */
    uint64_t point_count;
    /**
     * Corners replaced by fillets, per layer.
     */
    uint64_t smoothed_corners;
    /**
     * Extruded length of the tour.
     */
    double pattern_length_mm;
    /**
     * Extruded length of the extra pass.
     */
    double pass_length_mm;
    /**
     * Length of the travel moves.
     */
    double travel_length_mm;
    /**
     * Pattern + pass: the extrusion length.
     */
    double total_extruded_mm;
    /**
     * total_extruded_mm / speed.
     */
    double extrusion_time_s;
    /**
     * travel_length_mm / travel speed.
     */
    double travel_time_s;
    /**
     * extrusion_time_s + travel_time_s.
     */
    double print_time_s;
    /**
     * Largest turn of any extrusion loop before smoothing (seams included).
     */
    double input_max_turn_deg;
    /**
     * Largest turn of any extrusion segment of the output.
     */
    double max_turn_deg;
    /**
     * Largest distance of a fillet from its corner path (≤ the tolerance; 0 when off).
     */
    double max_smoothing_deviation_mm;
    /**
     * Longest distance between consecutive points of an extrusion segment.
     */
    double max_segment_length_mm;
} decayfab_toolpath_metrics;

/**
 * Measurements of one layer. Set `struct_size` = sizeof(decayfab_layer_metrics) before
 * calling `decayfab_toolpath_layer_metrics_get`. Lengths mm, time s.
 */
typedef struct decayfab_layer_metrics {
    /**
     * sizeof(decayfab_layer_metrics), set by the caller.
     */
    uint32_t struct_size;
    /**
     * Segments of the layer.
     */
    uint32_t segments;
    /**
     * Points of the layer.
     */
    uint64_t points;
    /**
     * Nozzle height.
     */
    double z_mm;
    double pattern_length_mm;
    double pass_length_mm;
    double travel_length_mm;
    /**
     * Pattern + pass.
     */
    double extruded_mm;
    /**
     * extruded / speed + travel / travel speed.
     */
    double print_time_s;
} decayfab_layer_metrics;

/**
 * Options of `decayfab_tour_new`. Fill with `decayfab_tour_options_default`.
 */
typedef struct decayfab_tour_options {
    /**
     * sizeof(decayfab_tour_options).
     */
    uint32_t struct_size;
    /**
     * One of `DECAYFAB_TOUR_*` algorithms (default DECAYFAB_TOUR_STRAIGHT_MST).
     */
    uint32_t algorithm;
    /**
     * One of `DECAYFAB_TOUR_START_*` (default DECAYFAB_TOUR_START_DEFAULT).
     */
    uint32_t start;
    /**
     * Start vertex, read for DECAYFAB_TOUR_START_VERTEX (must have edges).
     */
    uint32_t start_vertex;
    /**
     * Start edge, read for DECAYFAB_TOUR_START_EDGE.
     */
    uint32_t start_edge;
    /**
     * For DECAYFAB_TOUR_START_EDGE: 1 to traverse the edge from its first vertex to its second
     * (default), 0 the other way.
     */
    uint32_t start_forward;
    /**
     * DECAYFAB_TOUR_FLEURY_SMALLEST_TURN refuses graphs with more edges than this
     * (OUT_OF_RANGE; default 1000000).
     */
    uint64_t fleury_max_edges;
} decayfab_tour_options;

/**
 * Measurements of a tour. Set `struct_size` = sizeof(decayfab_tour_metrics) before calling
 * `decayfab_tour_metrics_get`. Angles in degrees (0 = straight on, 180 = reversal), lengths mm.
 */
typedef struct decayfab_tour_metrics {
    /**
     * sizeof(decayfab_tour_metrics), set by the caller.
     */
    uint32_t struct_size;
    /**
     * Traversals (= edges of the graph).
     */
    uint64_t edges;
    /**
     * Transitions measured (= edges: a closed circuit of m edges has m transitions).
     */
    uint64_t transitions;
    /**
     * Closed circuits (= connected components with edges).
     */
    uint64_t circuits;
    /**
     * Travel moves between circuits: circuits − 1.
     */
    uint64_t jumps;
    /**
     * Points where the walk crosses itself (1 per straight 4-valent vertex).
     */
    uint64_t self_crossings;
    /**
     * Mean turn per transition.
     */
    double average_turn_deg;
    /**
     * Largest turn.
     */
    double max_turn_deg;
    /**
     * Sum of all turns.
     */
    double total_turn_deg;
    /**
     * Lower bound on the mean turn of any tour of this graph (LB).
     */
    double lower_bound_deg;
    /**
     * Lower bound on the total turn.
     */
    double lower_bound_total_deg;
    /**
     * average_turn_deg − lower_bound_deg (≥ 0).
     */
    double gap_deg;
    /**
     * Printed length: the sum of the edge lengths.
     */
    double length_mm;
    /**
     * Sum of the straight jump distances.
     */
    double jump_length_mm;
} decayfab_tour_metrics;

/**
 * Options of `decayfab_triangulate`. Fill with `decayfab_triangulation_options_default`.
 */
typedef struct decayfab_triangulation_options {
    /**
     * sizeof(decayfab_triangulation_options).
     */
    uint32_t struct_size;
    /**
     * 1: resample the shape's rings at the local target spacing (default); 0: ring vertices as given.
     */
    uint32_t resample_boundary;
    /**
     * 1: make the number of boundary vertices even (wanted for all-quad meshes); default 0.
     */
    uint32_t even_boundary;
    /**
     * `DECAYFAB_SPACING_*`: where the target spacing comes from (default AUTO).
     */
    uint32_t spacing;
    /**
     * `DECAYFAB_MESH_KIND_*` the material spacing is for (default quad, as dithering's default).
     */
    uint32_t mesh_kind;
    /**
     * Drop points within `clearance` × the local spacing of the boundary, in [0, 10]
     * (default 0.24, below dithering's clearance so that no dithered point is dropped).
     */
    double clearance;
    /**
     * The spacing with `DECAYFAB_SPACING_CONSTANT`, mm (> 0; default 0 = unset).
     */
    double spacing_mm;
} decayfab_triangulation_options;

/**
 * What `decayfab_triangulate` did; read it through `decayfab_mesh_triangulation_report`.
 * Fields may be added at the end in later versions: read only what `struct_size` covers.
 */
typedef struct decayfab_triangulation_report {
    /**
     * sizeof(decayfab_triangulation_report) of the library that wrote it.
     */
    uint32_t struct_size;
    /**
     * 1 if `even_boundary` added a split to make the boundary vertex count even.
     */
    uint32_t parity_split;
    /**
     * Boundary vertices of the mesh.
     */
    size_t boundary_vertex_count;
    /**
     * Input points that became boundary vertices (on a ring, with clearance 0).
     */
    size_t samples_on_boundary;
    /**
     * Input points outside the shape or in a hole, dropped.
     */
    size_t dropped_outside;
    /**
     * Input points inside but within the clearance of the boundary, dropped.
     */
    size_t dropped_close;
    /**
     * Input points that exactly duplicated an earlier point or a boundary vertex (merged).
     */
    size_t merged_duplicates;
} decayfab_triangulation_report;

#ifdef __cplusplus
extern "C" {
#endif /* __cplusplus */

/**
 * The library's version packed as `major << 16 | minor << 8 | patch` (compare with
 * `DECAYFAB_VERSION` from the header to detect a header/library mismatch).
 */
uint32_t decayfab_version(void);

/**
 * The library's version as a static NUL-terminated string, e.g. "0.1.0" (never freed).
 */
const char *decayfab_version_string(void);

/**
 * Copies the calling thread's last error message (UTF-8, NUL-terminated) into `buffer`.
 *
 * - `buffer`: `capacity` bytes, or NULL with `capacity` 0 to ask for the size;
 * - `out_len`: receives the message length in bytes without the NUL (so `*out_len + 1` bytes
 *   are needed), also when the buffer is too small. Must not be NULL.
 *
 * The message is the one of the most recent failed call on this thread (empty if none); a
 * successful call does not clear it. Returns `DECAYFAB_OK`, `DECAYFAB_ERROR_NULL_ARGUMENT`
 * or `DECAYFAB_ERROR_BUFFER_TOO_SMALL`. This function does not change the message.
 */
int32_t decayfab_last_error_message(char *buffer, size_t capacity, size_t *out_len);

/**
 * A static English description of a status code, e.g. "null argument" (never freed).
 */
const char *decayfab_status_name(int32_t status);

/**
 * Fills `*options` with the alignment defaults (30 iterations, λ 0.5, α 0.3 → 0, β 0.2,
 * flips on, spacing-weighted rule, smoothed field, 9 histogram bins, spacing AUTO). The
 * pipeline aligns with a stronger spacing term (β 0.5) and a longer step (λ 0.75).
 */
int32_t decayfab_align_options_default(struct decayfab_align_options *options);

/**
 * Moves the vertices of the triangle mesh `mesh` and flips its edges so that its edges run
 * along `field`, keeping the shape, the boundary and the target spacing (after Lai, Kobbelt
 * and Hu 2008).
 *
 * - `mesh`: a triangle mesh (e.g. from `decayfab_triangulate`); `shape`: the shape it fills
 *   (boundary vertices slide along it); `field`: the cross field (for the medial pattern, the
 *   field rotated by 45°: `decayfab_field_new_rotated`).
 * - `material`: the target spacing's source with `DECAYFAB_SPACING_AUTO` or `_MATERIAL`; may be
 *   NULL (AUTO then uses the spacing the mesh was triangulated to).
 * - `options`: NULL for the defaults; `progress`, `user_data`: progress callback (NULL: none).
 * - `out_mesh`: receives the aligned mesh (same vertex count and numbering, same boundary
 *   loops); it holds the report (`decayfab_mesh_align_report`, `_align_histogram`,
 *   `_align_singularities`) and the target spacing. Free it with `decayfab_mesh_free`.
 *
 * Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT (a face that is not a triangle, no
 * spacing source, unknown enum, bad flag or struct_size, a spacing not finite and > 0),
 * OUT_OF_RANGE (an option; the message names `options.<field>`), NON_FINITE, CANCELLED.
 */
int32_t decayfab_align(const struct decayfab_mesh *mesh,
                       const struct decayfab_shape *shape,
                       const struct decayfab_field *field,
                       const struct decayfab_material *material,
                       const struct decayfab_align_options *options,
                       decayfab_progress_fn progress,
                       void *user_data,
                       struct decayfab_mesh **out_mesh);

/**
 * Gives a const pointer to the report of the alignment that made `mesh` (valid until the mesh
 * is freed). Fails with INVALID_ARGUMENT for a mesh not made by `decayfab_align`.
 */
int32_t decayfab_mesh_align_report(const struct decayfab_mesh *mesh,
                                   const struct decayfab_align_report **out_report);

/**
 * Gives a deviation histogram of the alignment that made `mesh` as a const pointer to
 * `uint64_t[bins]` (valid until the mesh is freed): bin k counts the edges with δ in
 * [45k/bins, 45(k+1)/bins) degrees, the last bin also 45° exactly. `which` is
 * `DECAYFAB_ALIGN_BEFORE` (the input mesh) or `DECAYFAB_ALIGN_AFTER`. Fails with
 * INVALID_ARGUMENT for a mesh not made by `decayfab_align` or an unknown `which`.
 */
int32_t decayfab_mesh_align_histogram(const struct decayfab_mesh *mesh,
                                      uint32_t which,
                                      const uint64_t **out_counts,
                                      size_t *out_bins);

/**
 * Gives the singularities of the field the mesh was aligned to (faces of the input mesh) as
 * const pointers valid until the mesh is freed: `out_xy` → `double[2 * count]` face centroids
 * (mm), `out_index_quarters` → `int32_t[count]` (+1 = index +1/4), `out_faces` →
 * `int32_t[count]` face numbers of the input mesh. Fails with INVALID_ARGUMENT for a mesh not
 * made by `decayfab_align`.
 */
int32_t decayfab_mesh_align_singularities(const struct decayfab_mesh *mesh,
                                          const double **out_xy,
                                          const int32_t **out_index_quarters,
                                          const int32_t **out_faces,
                                          size_t *out_count);

/**
 * Fills `*options` with the dithering defaults (LBG, quad mesh, count from spacing, seed 0,
 * clearance 0.3; see each field).
 */
int32_t decayfab_dither_options_default(struct decayfab_dither_options *options);

/**
 * Samples points on `shape` whose density follows the material density of `material`.
 *
 * - `shape`, `material`: handles (not modified).
 * - `options`: NULL for the defaults (`decayfab_dither_options_default`).
 * - `progress`, `user_data`: progress callback (NULL: none), called between iterations.
 * - `out_points`: receives a new handle (free it with `decayfab_points_free`); every point
 *   lies inside the shape, outside its holes, clear of the boundary.
 *
 * Same inputs and seed give the same points bit for bit. Errors: NULL_ARGUMENT,
 * INVALID_HANDLE, INVALID_ARGUMENT (unknown enum value, bad struct_size, an option outside its
 * domain: the message names `options.<field>`), OUT_OF_RANGE (an option out of its range,
 * or a target of more than DECAYFAB_DITHER_MAX_POINTS points), NON_FINITE, CANCELLED.
 */
int32_t decayfab_dither(const struct decayfab_shape *shape,
                        const struct decayfab_material *material,
                        const struct decayfab_dither_options *options,
                        decayfab_progress_fn progress,
                        void *user_data,
                        struct decayfab_points **out_points);

/**
 * Creates a point set from the host's own points: `xy` is `double[2 * count]`, interleaved
 * x, y in mm, each finite (count may be 0, then `xy` may be NULL). Such a set has no dithering
 * report. Free it with `decayfab_points_free`.
 *
 * Errors: NULL_ARGUMENT, NON_FINITE (names the coordinate index), OUT_OF_RANGE (count above
 * 2^30 − 1, or so large that 2 * count overflows).
 */
int32_t decayfab_points_new(const double *xy, size_t count, struct decayfab_points **out_points);

/**
 * Releases a point set (NULL is a no-op). Meshes built from it stay valid.
 */
void decayfab_points_free(struct decayfab_points *points);

/**
 * Writes the number of points to `out_count`.
 */
int32_t decayfab_points_count(const struct decayfab_points *points, size_t *out_count);

/**
 * Gives the points as a const pointer to `double[2 * count]` (interleaved x, y in mm) and
 * their count. The pointer stays valid until the handle is freed (never free it); when the
 * count is 0 it must not be read through.
 */
int32_t decayfab_points_xy(const struct decayfab_points *points, const double **out_xy, size_t *out_count);

/**
 * Copies the points into a caller buffer `double[capacity]` as interleaved x, y (mm).
 *
 * `*out_len` receives the number of doubles (2 × the point count) on success and on
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL (then nothing else is written); pass `buffer` NULL with
 * `capacity` 0 to ask for the size. `out_len` must not be NULL.
 */
int32_t decayfab_points_copy_xy(const struct decayfab_points *points,
                                double *buffer,
                                size_t capacity,
                                size_t *out_len);

/**
 * Gives a const pointer to the report of the dithering that made `points` (valid until the
 * handle is freed; never free it). Fails with INVALID_ARGUMENT for points made by
 * `decayfab_points_new`, which have no report.
 */
int32_t decayfab_points_dither_report(const struct decayfab_points *points,
                                      const struct decayfab_dither_report **out_report);

/**
 * Evaluates the point spacing the dithering sampled for, d(x) = 1/√n(x) in mm (the count
 * mode's scale included; the formula extended beyond the shape), at `count` points
 * (`double xy[2 * count]`, mm) into `out_spacing_mm` (`double[count]`). Triangulation and
 * alignment use this spacing by default. Fails with INVALID_ARGUMENT for points made by
 * `decayfab_points_new`.
 */
int32_t decayfab_points_target_spacing(const struct decayfab_points *points,
                                       const double *xy,
                                       size_t count,
                                       double *out_spacing_mm);

/**
 * Writes an SVG preview of the points (dots of `radius_mm` > 0) over `shape` to the UTF-8
 * `path` (user unit 1 mm, +y up). Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT
 * (radius ≤ 0, path not UTF-8), NON_FINITE, IO.
 */
int32_t decayfab_points_write_svg(const struct decayfab_points *points,
                                  const struct decayfab_shape *shape,
                                  double radius_mm,
                                  const char *path);

/**
 * Fills `*options` with the SVG defaults (stroke 0.5 mm, travel shown, start marker, no
 * arrows, 5 mm margin).
 */
int32_t decayfab_svg_options_default(struct decayfab_svg_options *options);

/**
 * Fills `*options` with the G-code defaults (M106 / M107, 3 decimals, header on).
 */
int32_t decayfab_gcode_options_default(struct decayfab_gcode_options *options);

/**
 * Writes the SVG preview of `toolpath` to the UTF-8 `path`: per layer the pattern, the pass,
 * dashed travel moves and optional direction arrows, over the outline of `shape` (NULL for
 * none). `options`: NULL for the defaults.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT / NON_FINITE naming the bad
 * `options.<field>`, or a path that is not UTF-8; IO naming the path.
 */
int32_t decayfab_toolpath_write_svg(const struct decayfab_toolpath *toolpath,
                                    const struct decayfab_shape *shape,
                                    const struct decayfab_svg_options *options,
                                    const char *path);

/**
 * Copies the SVG preview (as `decayfab_toolpath_write_svg`) NUL-terminated into the caller's
 * `char buffer[capacity]`. `*out_len` receives the text length in bytes without the NUL, also
 * when the buffer is too small (then DECAYFAB_ERROR_BUFFER_TOO_SMALL: `*out_len + 1` bytes are
 * needed, nothing else is written); `buffer` may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_toolpath_svg_text(const struct decayfab_toolpath *toolpath,
                                   const struct decayfab_shape *shape,
                                   const struct decayfab_svg_options *options,
                                   char *buffer,
                                   size_t capacity,
                                   size_t *out_len);

/**
 * Writes one CSV row per toolpath point to the UTF-8 `path`, columns
 * `layer,segment,kind,x_mm,y_mm,z_mm,extrude,cumulative_mm` (kind pattern, pass or travel;
 * cumulative = xy path length from the first point), 6 decimals, after a header line.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a path that is not UTF-8; IO.
 */
int32_t decayfab_toolpath_write_csv(const struct decayfab_toolpath *toolpath, const char *path);

/**
 * Copies the CSV text (as `decayfab_toolpath_write_csv`) into the caller's
 * `char buffer[capacity]`, with the size rules of `decayfab_toolpath_svg_text`.
 */
int32_t decayfab_toolpath_csv_text(const struct decayfab_toolpath *toolpath,
                                   char *buffer,
                                   size_t capacity,
                                   size_t *out_len);

/**
 * Writes the JSON report of `toolpath` to the UTF-8 `path`: format "decayfab-toolpath",
 * version 1, every toolpath metric (and per layer), the toolpath options, and the metrics of
 * `tour` under "tour" when `tour` is not NULL.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a path that is not UTF-8; IO.
 */
int32_t decayfab_toolpath_write_json(const struct decayfab_toolpath *toolpath,
                                     const struct decayfab_tour *tour,
                                     const char *path);

/**
 * Copies the JSON report (as `decayfab_toolpath_write_json`) into the caller's
 * `char buffer[capacity]`, with the size rules of `decayfab_toolpath_svg_text`.
 */
int32_t decayfab_toolpath_json_text(const struct decayfab_toolpath *toolpath,
                                    const struct decayfab_tour *tour,
                                    char *buffer,
                                    size_t capacity,
                                    size_t *out_len);

/**
 * Writes G-code for gantry extruders to the UTF-8 `path`: G21, G90, then one
 * `G1 X.. Y.. Z.. F..` line per toolpath point, extrusion segments bracketed by the on/off
 * commands, feeds from the toolpath's speeds (mm/min). `options`: NULL for the defaults.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a bad command (empty, several
 * lines, not UTF-8) or flag; OUT_OF_RANGE for decimals above 9; IO.
 */
int32_t decayfab_toolpath_write_gcode(const struct decayfab_toolpath *toolpath,
                                      const struct decayfab_gcode_options *options,
                                      const char *path);

/**
 * Copies the G-code (as `decayfab_toolpath_write_gcode`) into the caller's
 * `char buffer[capacity]`, with the size rules of `decayfab_toolpath_svg_text`.
 */
int32_t decayfab_toolpath_gcode_text(const struct decayfab_toolpath *toolpath,
                                     const struct decayfab_gcode_options *options,
                                     char *buffer,
                                     size_t capacity,
                                     size_t *out_len);

/**
 * Creates the field of the same cross everywhere: `angle_deg` degrees counter-clockwise from +x.
 */
int32_t decayfab_field_new_constant(double angle_deg, struct decayfab_field **out_field);

/**
 * Creates the field pointing away from (`center_x`, `center_y`) mm (confidence 0 at the centre).
 * As a cross it equals the tangential field about the same centre.
 */
int32_t decayfab_field_new_radial(double center_x, double center_y, struct decayfab_field **out_field);

/**
 * Creates the field circling (`center_x`, `center_y`) mm counter-clockwise (radial + 90°;
 * confidence 0 at the centre).
 */
int32_t decayfab_field_new_tangential(double center_x, double center_y, struct decayfab_field **out_field);

/**
 * Creates the field tangent to a polyline: `xy` is `double[2 * count]` (mm, count ≥ 2,
 * consecutive points distinct); `closed` (0 or 1) adds the segment from the last point to the
 * first. With `blend_mm` = 0 the angle is the nearest segment's direction; with `blend_mm` > 0
 * the segments' crosses are blended with weights exp(−((d − d_min) / blend_mm)²), which makes the
 * field continuous (confidence = agreement of the blend). Cost per query: O(segments).
 */
int32_t decayfab_field_new_polyline(const double *xy,
                                    size_t count,
                                    uint32_t closed,
                                    double blend_mm,
                                    struct decayfab_field **out_field);

/**
 * Fills `*options` with the gradient defaults (step 0.5 mm, floor 1e-6 / mm).
 */
int32_t decayfab_gradient_options_default(struct decayfab_gradient_options *options);

/**
 * Creates the field along the gradient ∇ρ of `map` (steepest ascent, by central differences);
 * `options` NULL for the defaults. The map's handle may be freed afterwards.
 */
int32_t decayfab_field_new_gradient(const struct decayfab_map *map,
                                    const struct decayfab_gradient_options *options,
                                    struct decayfab_field **out_field);

/**
 * Creates the field along the isolines of `map` (the gradient direction + 90°); `options`
 * NULL for the defaults. The map's handle may be freed afterwards.
 */
int32_t decayfab_field_new_isoline(const struct decayfab_map *map,
                                   const struct decayfab_gradient_options *options,
                                   struct decayfab_field **out_field);

/**
 * Creates the field of the dominant isoline direction of a grey image (its structure tensor,
 * smoothed by a Gaussian of `sigma_mm` > 0), the image stretched over the rectangle
 * (`min_x`, `min_y`, `width_mm`, `height_mm`); confidence = coherence (0 where the image is flat).
 *
 * `pixels`: row-major, row 0 at the top: `uint8_t[width * height]` with `bits` = 8,
 * `uint16_t[width * height]` with `bits` = 16, or `float[width * height]` with `bits` = 32
 * (any finite range). At most 2^28 pixels. The pixels are copied.
 */
int32_t decayfab_field_new_gray_pixels(const void *pixels,
                                       uint32_t width,
                                       uint32_t height,
                                       uint32_t bits,
                                       double min_x,
                                       double min_y,
                                       double width_mm,
                                       double height_mm,
                                       double sigma_mm,
                                       struct decayfab_field **out_field);

/**
 * Creates the field interpolating crosses given at sample points: `xy` is `double[2 * count]`
 * (mm, count ≥ 1, no two equal), `angles_deg` is `double[count]` (degrees); inverse-distance
 * weighting of the crosses with exponent `power` in [0.5, 16] (2 is the usual choice). At a
 * sample the sample's angle is returned unchanged; confidence = agreement of the blend. Cost per
 * query: O(count).
 */
int32_t decayfab_field_new_samples(const double *xy,
                                   const double *angles_deg,
                                   size_t count,
                                   double power,
                                   struct decayfab_field **out_field);

/**
 * Creates the field of the first principal stress direction of a user stress function:
 * θ = ½ atan2(2σxy, σxx − σyy), confidence |σ1 − σ2| / (|σ1| + |σ2|) (0 for isotropic, zero or
 * non-finite stress).
 *
 * The function is called during later calls that evaluate the field (alignment, smoothing,
 * the pipeline...), only on the thread that made that call, one call at a time, and never
 * after that call has returned (see "Thread safety"). `function` and `user_data` must stay
 * valid until every handle built from this field is freed. It must be pure.
 */
int32_t decayfab_field_new_principal_stress(decayfab_stress_fn function,
                                            void *user_data,
                                            struct decayfab_field **out_field);

/**
 * Creates `field` turned by `offset_deg` degrees counter-clockwise (finite). The medial-graph
 * pattern meshes with the field rotated by 45° so that its strands run along the unrotated field.
 */
int32_t decayfab_field_new_rotated(const struct decayfab_field *field,
                                   double offset_deg,
                                   struct decayfab_field **out_field);

/**
 * Creates a field from one cross angle per vertex of `mesh`: `angles_deg` is `double[count]`,
 * degrees, count = the vertex count. Inside a face the crosses are blended barycentrically
 * (polygons fanned from their first vertex); outside every face the nearest vertex's cross is
 * used. The field keeps a copy of the mesh geometry (the mesh may be freed) and its singular
 * faces (`decayfab_field_singularities`).
 */
int32_t decayfab_field_new_mesh_angles(const struct decayfab_mesh *mesh,
                                       const double *angles_deg,
                                       size_t count,
                                       struct decayfab_field **out_field);

/**
 * Fills `*options` with the cross-field defaults (smoothness 1, data weight 0.1, boundary off,
 * tolerance 1e-8, at most 10000 iterations).
 */
int32_t decayfab_cross_field_options_default(struct decayfab_cross_field_options *options);

/**
 * Smooths `field` sampled at the vertices of `mesh` into a per-vertex cross field (minimising
 * s Σ_edges |z_i − z_j|² + Σ_i c_i |z_i − z_i⁰|², z = e^{4iθ}) and creates the field that
 * interpolates it over the mesh (as `decayfab_field_new_mesh_angles` does).
 *
 * - `options`: NULL for the defaults; `progress`, `user_data`: called after each solver iteration.
 * - `out_field`: receives the new field; it also gives the per-vertex angles
 *   (`decayfab_field_vertex_angles`), the singularities (`decayfab_field_singularities`) and the
 *   solver report (`decayfab_field_cross_report`).
 *
 * Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT (unknown enum, bad struct_size,
 * nothing to align to: zero confidence everywhere with boundary alignment off), OUT_OF_RANGE,
 * NON_FINITE, CANCELLED.
 */
int32_t decayfab_field_new_smoothed(const struct decayfab_mesh *mesh,
                                    const struct decayfab_field *field,
                                    const struct decayfab_cross_field_options *options,
                                    decayfab_progress_fn progress,
                                    void *user_data,
                                    struct decayfab_field **out_field);

/**
 * Releases a field (NULL is a no-op). Fields and meshes built from it stay valid.
 */
void decayfab_field_free(struct decayfab_field *field);

/**
 * Evaluates the field's angle at `count` points (`double xy[2 * count]`, mm) into
 * `out_angle_deg` (`double[count]`), degrees counter-clockwise from +x. The angle names a
 * cross: θ and θ + 90° are the same; which representative is returned depends on the source.
 */
int32_t decayfab_field_evaluate(const struct decayfab_field *field,
                                const double *xy,
                                size_t count,
                                double *out_angle_deg);

/**
 * Evaluates how far the field's angle can be trusted, in [0, 1], at `count` points
 * (`double xy[2 * count]`, mm) into `out_confidence` (`double[count]`).
 */
int32_t decayfab_field_confidence(const struct decayfab_field *field,
                                  const double *xy,
                                  size_t count,
                                  double *out_confidence);

/**
 * Gives the per-vertex angles of a mesh field (made by `decayfab_field_new_smoothed`, in
 * (−45°, 45°], or by `decayfab_field_new_mesh_angles`, as given) as a const pointer to
 * `double[count]`, degrees, count = the mesh's vertex count. Valid until the field is freed.
 * Fails with INVALID_ARGUMENT for other fields.
 */
int32_t decayfab_field_vertex_angles(const struct decayfab_field *field,
                                     const double **out_angles_deg,
                                     size_t *out_count);

/**
 * Gives the singularities of a mesh field (faces around which the cross turns) as const
 * pointers valid until the field is freed: `out_xy` → `double[2 * count]` face centroids (mm),
 * `out_index_quarters` → `int32_t[count]` indices in quarter turns (+1 = index +1/4),
 * `out_faces` → `int32_t[count]` face numbers of the mesh. Fails with INVALID_ARGUMENT for
 * fields not made on a mesh.
 */
int32_t decayfab_field_singularities(const struct decayfab_field *field,
                                     const double **out_xy,
                                     const int32_t **out_index_quarters,
                                     const int32_t **out_faces,
                                     size_t *out_count);

/**
 * Gives a const pointer to the solver report of a field made by `decayfab_field_new_smoothed`
 * (valid until the field is freed). Fails with INVALID_ARGUMENT for other fields.
 */
int32_t decayfab_field_cross_report(const struct decayfab_field *field,
                                    const struct decayfab_cross_field_report **out_report);

/**
 * Fills `*options` with the defaults (duplicate_edges 1).
 */
int32_t decayfab_dual_options_default(struct decayfab_dual_options *options);

/**
 * Creates the medial graph of `mesh`: a vertex at the midpoint of every mesh edge (vertex v is
 * mesh edge v), and in every face the cycle through its edge midpoints. Degrees are 4 at
 * interior edges and 2 at boundary edges, so the graph is Eulerian; its straight strands run at
 * 45° to the mesh edges.
 *
 * - `mesh`: a mesh with at least one face, edge-connected, with convex faces.
 * - `out_graph`: receives the new handle; free it with `decayfab_graph_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a mesh without faces, a
 * disconnected mesh (the message counts the components) or a non-convex face.
 */
int32_t decayfab_graph_new_medial(const struct decayfab_mesh *mesh, struct decayfab_graph **out_graph);

/**
 * Creates the Eulerian dual graph of `mesh`: face centroids (vertex f is face f) joined across
 * interior edges, odd faces paired by paths along the boundary, and (with
 * `options->duplicate_edges`) doubled dual edges where parity still needs them. Use it for
 * quad meshes; the dual of a mesh with many triangles needs many doubled edges.
 *
 * - `mesh`: a mesh with at least one face, edge-connected.
 * - `options`: NULL for the defaults.
 * - `out_graph`: receives the new handle; free it with `decayfab_graph_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a bad struct_size or flag, a mesh
 * without faces, a disconnected mesh, or odd faces left with duplicate_edges 0.
 */
int32_t decayfab_graph_new_dual(const struct decayfab_mesh *mesh,
                                const struct decayfab_dual_options *options,
                                struct decayfab_graph **out_graph);

/**
 * Creates a graph from vertex positions and straight edges; the rotation system is computed
 * from the geometry (edges sorted by angle around each vertex). The graph need not be
 * Eulerian, but a tour needs every degree even (check with `decayfab_graph_validate`).
 *
 * - `xy`: `double[2 * vertex_count]`, interleaved x, y in mm, finite.
 * - `edges`: `uint32_t[2 * edge_count]`, vertex index pairs (0-based); no self-loops and no
 *   edge between coincident vertices; parallel edges are allowed. NULL if `edge_count` is 0.
 * - `out_graph`: receives the new handle; free it with `decayfab_graph_free`.
 *
 * Errors: NULL_ARGUMENT; NON_FINITE (names the coordinate); OUT_OF_RANGE for counts above
 * DECAYFAB_MAX_ARRAY_LEN / 2; INVALID_ARGUMENT naming the bad edge.
 */
int32_t decayfab_graph_new(const double *xy,
                           size_t vertex_count,
                           const uint32_t *edges,
                           size_t edge_count,
                           struct decayfab_graph **out_graph);

/**
 * Releases a graph (NULL is a no-op). Tours and toolpaths built from it stay valid.
 */
void decayfab_graph_free(struct decayfab_graph *graph);

/**
 * Writes the number of vertices to `out_count`.
 */
int32_t decayfab_graph_vertex_count(const struct decayfab_graph *graph, size_t *out_count);

/**
 * Writes the number of edges to `out_count`.
 */
int32_t decayfab_graph_edge_count(const struct decayfab_graph *graph, size_t *out_count);

/**
 * Gives the vertex positions as a const pointer to `double[2 * count]` (x, y in mm), valid
 * until the graph is freed; `*out_count` receives the vertex count.
 */
int32_t decayfab_graph_positions(const struct decayfab_graph *graph,
                                 const double **out_xy,
                                 size_t *out_count);

/**
 * Copies the vertex positions into the caller's `double xy[capacity]` (x, y in mm,
 * interleaved). `*out_len` receives the number of doubles, 2 · vertex count, also when the
 * buffer is too small (then DECAYFAB_ERROR_BUFFER_TOO_SMALL and nothing else is written);
 * `xy` may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_graph_copy_positions(const struct decayfab_graph *graph,
                                      double *xy,
                                      size_t capacity,
                                      size_t *out_len);

/**
 * Gives the edges as a const pointer to `uint32_t[2 * count]` (the two vertex indices of each
 * edge), valid until the graph is freed; `*out_count` receives the edge count.
 */
int32_t decayfab_graph_edges(const struct decayfab_graph *graph,
                             const uint32_t **out_edges,
                             size_t *out_count);

/**
 * Copies the edges into the caller's `uint32_t edges[capacity]` (vertex index pairs).
 * `*out_len` receives the number of integers, 2 · edge count, also when the buffer is too small
 * (then DECAYFAB_ERROR_BUFFER_TOO_SMALL); `edges` may be NULL with `capacity` 0.
 */
int32_t decayfab_graph_copy_edges(const struct decayfab_graph *graph,
                                  uint32_t *edges,
                                  size_t capacity,
                                  size_t *out_len);

/**
 * Copies the degree histogram into the caller's `size_t histogram[capacity]`: `histogram[d]`
 * vertices have degree d, for d = 0 to the largest degree. `*out_len` receives the largest
 * degree + 1 (0 for a graph without vertices), also when the buffer is too small (then
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL); `histogram` may be NULL with `capacity` 0.
 */
int32_t decayfab_graph_degree_histogram(const struct decayfab_graph *graph,
                                        size_t *histogram,
                                        size_t capacity,
                                        size_t *out_len);

/**
 * Checks the graph's invariants (rotation system, edge ends) and fills `*out_report` with its
 * Euler properties. `out_report->struct_size` must be set by the caller.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for an unknown struct_size;
 * INTERNAL if the graph breaks an invariant (a bug: graphs made by this API are valid).
 */
int32_t decayfab_graph_validate(const struct decayfab_graph *graph, struct decayfab_graph_report *out_report);

/**
 * Fills `*profile` with the defaults (radius 10 mm, peak 1, floor 0, smoothstep).
 */
int32_t decayfab_radial_profile_default(struct decayfab_radial_profile *profile);

/**
 * Fills `*options` with the gyroid defaults (period 20 mm, z 0, no phase, no rotation).
 */
int32_t decayfab_gyroid_options_default(struct decayfab_gyroid_options *options);

/**
 * Fills `*options` with the image defaults (no inversion, clamp to edge, ignore alpha).
 */
int32_t decayfab_image_options_default(struct decayfab_image_options *options);

/**
 * Creates the map ρ = `value` (in [0, 1]) everywhere.
 */
int32_t decayfab_map_new_constant(double value, struct decayfab_map **out_map);

/**
 * Creates a point source at (`center_x`, `center_y`) mm with `profile` (NULL: defaults).
 * ρ = floor + (peak − floor)·w(d / radius) within the radius, floor beyond.
 */
int32_t decayfab_map_new_point(double center_x,
                               double center_y,
                               const struct decayfab_radial_profile *profile,
                               struct decayfab_map **out_map);

/**
 * Creates a line source along the polyline `xy` (`double[2 * count]`, mm, count ≥ 1) with
 * `profile` (NULL: defaults), d being the distance to the polyline.
 */
int32_t decayfab_map_new_line(const double *xy,
                              size_t count,
                              const struct decayfab_radial_profile *profile,
                              struct decayfab_map **out_map);

/**
 * Creates a gyroid slice ρ = ½ + g/3 with g = sin(ku)cos(kv) + sin(kv)cos(kz) + sin(kz)cos(ku),
 * k = 2π / period (options NULL: defaults).
 */
int32_t decayfab_map_new_gyroid(const struct decayfab_gyroid_options *options, struct decayfab_map **out_map);

/**
 * Creates a map from a user function `function(user_data, x_mm, y_mm)`.
 *
 * The function is called during later calls that evaluate the map (dithering, previews,
 * material totals, the pipeline...), only on the thread that made that call, one call at a
 * time, and never after that call has returned: such calls run their work on the calling
 * thread alone (see "Thread safety"). `function` and `user_data` must stay valid until every
 * handle built from this map (maps, materials, fields, points, meshes, results holding it) is
 * freed. It must be pure (same point, same value); NaN reads 0, values are clamped to [0, 1].
 */
int32_t decayfab_map_new_function(decayfab_density_fn function,
                                  void *user_data,
                                  struct decayfab_map **out_map);

/**
 * Creates a map from a PNG, JPEG or TIFF file (8 or 16 bit, grey or colour) at the
 * UTF-8 `path`, stretched over the rectangle (`min_x`, `min_y`, `width_mm`, `height_mm`).
 * Errors: IO (cannot read), FORMAT (empty, corrupt, unsupported, over 2^28 pixels).
 */
int32_t decayfab_map_new_image_file(const char *path,
                                    double min_x,
                                    double min_y,
                                    double width_mm,
                                    double height_mm,
                                    const struct decayfab_image_options *options,
                                    struct decayfab_map **out_map);

/**
 * Like `decayfab_map_new_image_file` for an encoded file already in memory (`bytes[length]`).
 */
int32_t decayfab_map_new_image_memory(const uint8_t *bytes,
                                      size_t length,
                                      double min_x,
                                      double min_y,
                                      double width_mm,
                                      double height_mm,
                                      const struct decayfab_image_options *options,
                                      struct decayfab_map **out_map);

/**
 * Creates a map from raw grey pixels, row-major, row 0 at the top: `uint8_t[width * height]`
 * with `bits` = 8 (pass the bytes), or `uint16_t[width * height]` with `bits` = 16.
 */
int32_t decayfab_map_new_gray_pixels(const void *pixels,
                                     uint32_t width,
                                     uint32_t height,
                                     uint32_t bits,
                                     double min_x,
                                     double min_y,
                                     double width_mm,
                                     double height_mm,
                                     const struct decayfab_image_options *options,
                                     struct decayfab_map **out_map);

/**
 * Combines `count` ≥ 1 maps (`maps[count]`, handles) with `operation` (`DECAYFAB_COMBINE_*`).
 * `weights` (`double[count]`, ≥ 0, not all 0) is read only for `DECAYFAB_COMBINE_BLEND` and
 * may be NULL otherwise.
 */
int32_t decayfab_map_new_combine(uint32_t operation,
                                 const struct decayfab_map *const *maps,
                                 size_t count,
                                 const double *weights,
                                 struct decayfab_map **out_map);

/**
 * Creates ρ'(x) = T(ρ(x)) for the transfer `curve` (`DECAYFAB_TRANSFER_*`) with
 * `parameters[parameter_count]` as the curve's documentation says (0 for invert, 1 for gamma,
 * 2 for clamp, 2·pairs for a table).
 */
int32_t decayfab_map_new_transfer(const struct decayfab_map *map,
                                  uint32_t curve,
                                  const double *parameters,
                                  size_t parameter_count,
                                  struct decayfab_map **out_map);

/**
 * Releases a map (NULL is a no-op). Maps, materials and results built from it stay valid.
 */
void decayfab_map_free(struct decayfab_map *map);

/**
 * Evaluates ρ at `count` points (`double xy[2 * count]`, mm) into `out_rho` (`double[count]`).
 */
int32_t decayfab_map_evaluate(const struct decayfab_map *map,
                              const double *xy,
                              size_t count,
                              double *out_rho);

/**
 * Writes a greyscale PNG of ρ over the rectangle (`min_x`, `min_y`, `width_mm`, `height_mm`)
 * at `mm_per_px` (> 0; at most 2^26 pixels) to the UTF-8 `path` (white = ρ 1).
 */
int32_t decayfab_map_write_preview_png(const struct decayfab_map *map,
                                       double min_x,
                                       double min_y,
                                       double width_mm,
                                       double height_mm,
                                       double mm_per_px,
                                       const char *path);

/**
 * Writes a PNG of ρ over `shape`'s bounding box at `mm_per_px`, transparent outside the shape
 * and in its holes, to the UTF-8 `path`.
 */
int32_t decayfab_map_write_shape_preview_png(const struct decayfab_map *map,
                                             const struct decayfab_shape *shape,
                                             double mm_per_px,
                                             const char *path);

/**
 * Creates the material density of `map`: ρ = 1 ↦ bead spacing `s_min_mm`, ρ = 0 ↦
 * `s_max_mm` (0 < s_min ≤ s_max), linear in L = strands / s; `strand_families` is
 * `DECAYFAB_STRANDS_ONE` or `DECAYFAB_STRANDS_TWO`.
 */
int32_t decayfab_material_new(const struct decayfab_map *map,
                              double s_min_mm,
                              double s_max_mm,
                              uint32_t strand_families,
                              struct decayfab_material **out_material);

/**
 * Releases a material (NULL is a no-op).
 */
void decayfab_material_free(struct decayfab_material *material);

/**
 * Evaluates L (1/mm, path length per area) at `count` points (`double xy[2 * count]`, mm) into
 * `out_length_per_mm2` — read as mm of bead per mm² — (`double[count]`).
 */
int32_t decayfab_material_length_density(const struct decayfab_material *material,
                                         const double *xy,
                                         size_t count,
                                         double *out_length_per_mm2);

/**
 * Writes ∫ L dA over `shape` (mm of bead path; the length the pattern should have) estimated
 * on a grid of `cell_mm` cells (> 0; at most 2^26 cells) to `out_length_mm`.
 */
int32_t decayfab_material_total_length(const struct decayfab_material *material,
                                       const struct decayfab_shape *shape,
                                       double cell_mm,
                                       double *out_length_mm);

/**
 * Creates a mesh from vertices and faces given as offsets and indices (CSR).
 *
 * - `xy`: `double[2 * vertex_count]`, interleaved x, y in mm, finite.
 * - `face_offsets`: `int32_t[face_count + 1]`, starting at 0, non-decreasing, the last equal
 *   to `index_count`; face f is `face_indices[face_offsets[f] .. face_offsets[f + 1]]`.
 * - `face_indices`: `int32_t[index_count]`, vertex indices, each face counter-clockwise.
 * - `out_mesh`: receives the new handle; free it with `decayfab_mesh_free`.
 *
 * Errors: NULL_ARGUMENT; NON_FINITE (names the coordinate); OUT_OF_RANGE (counts too large);
 * INVALID_ARGUMENT with a message naming the face or vertex for malformed offsets, a negative
 * or out-of-range index, a face with fewer than 3 vertices or a repeated vertex, a clockwise
 * or degenerate face, an edge used twice in one direction or by more than two faces, a
 * non-manifold vertex, or a vertex no face uses.
 */
int32_t decayfab_mesh_new(const double *xy,
                          size_t vertex_count,
                          const int32_t *face_offsets,
                          size_t face_count,
                          const int32_t *face_indices,
                          size_t index_count,
                          struct decayfab_mesh **out_mesh);

/**
 * Creates a mesh from vertices and four indices per face (RhinoCommon MeshFace layout).
 *
 * - `xy`: `double[2 * vertex_count]`, interleaved x, y in mm, finite.
 * - `faces`: `int32_t[4 * face_count]`; a face whose fourth index equals its third is a
 *   triangle, otherwise a quad; counter-clockwise.
 *
 * Errors as for `decayfab_mesh_new`.
 */
int32_t decayfab_mesh_new_faces4(const double *xy,
                                 size_t vertex_count,
                                 const int32_t *faces,
                                 size_t face_count,
                                 struct decayfab_mesh **out_mesh);

/**
 * Releases a mesh (NULL is a no-op). Meshes and fields built from it stay valid.
 */
void decayfab_mesh_free(struct decayfab_mesh *mesh);

/**
 * Writes the number of vertices to `out_count`.
 */
int32_t decayfab_mesh_vertex_count(const struct decayfab_mesh *mesh, size_t *out_count);

/**
 * Writes the number of faces to `out_count`.
 */
int32_t decayfab_mesh_face_count(const struct decayfab_mesh *mesh, size_t *out_count);

/**
 * Writes the number of edges (each counted once) to `out_count`.
 */
int32_t decayfab_mesh_edge_count(const struct decayfab_mesh *mesh, size_t *out_count);

/**
 * Writes the number of boundary loops (outer boundaries and holes) to `out_count`.
 */
int32_t decayfab_mesh_boundary_loop_count(const struct decayfab_mesh *mesh, size_t *out_count);

/**
 * Gives the vertices as a const pointer to `double[3 * count]`, interleaved x, y, z in mm with
 * z = 0 (the layout of RhinoCommon Point3d), and the vertex count. Valid until the mesh is freed.
 */
int32_t decayfab_mesh_vertices_xyz(const struct decayfab_mesh *mesh,
                                   const double **out_xyz,
                                   size_t *out_count);

/**
 * Gives the vertices as a const pointer to `double[2 * count]`, interleaved x, y in mm, and the
 * vertex count. Valid until the mesh is freed.
 */
int32_t decayfab_mesh_vertices_xy(const struct decayfab_mesh *mesh, const double **out_xy, size_t *out_count);

/**
 * Copies the vertices as interleaved x, y, z (z = 0, mm) into a caller buffer `double[capacity]`.
 * `*out_len` receives the number of doubles (3 × vertex count), also with
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL (then nothing else is written); `buffer` may be NULL with
 * `capacity` 0 to ask for the size.
 */
int32_t decayfab_mesh_copy_vertices_xyz(const struct decayfab_mesh *mesh,
                                        double *buffer,
                                        size_t capacity,
                                        size_t *out_len);

/**
 * Gives the faces as a const pointer to `int32_t[4 * count]` (RhinoCommon MeshFace layout: a
 * triangle repeats its third index as the fourth) and the face count. Valid until the mesh is
 * freed. Fails with INVALID_ARGUMENT, naming the face, if any face has more than 4 vertices:
 * use `decayfab_mesh_face_offsets` and `decayfab_mesh_face_indices` for such meshes.
 */
int32_t decayfab_mesh_faces4(const struct decayfab_mesh *mesh, const int32_t **out_faces, size_t *out_count);

/**
 * Copies the faces, four `int32_t` each as in `decayfab_mesh_faces4`, into a caller buffer
 * `int32_t[capacity]`. `*out_len` receives the number of integers (4 × face count), also with
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL; `buffer` may be NULL with `capacity` 0 to ask for the size.
 * Fails with INVALID_ARGUMENT if a face has more than 4 vertices (`out_len` not written).
 */
int32_t decayfab_mesh_copy_faces4(const struct decayfab_mesh *mesh,
                                  int32_t *buffer,
                                  size_t capacity,
                                  size_t *out_len);

/**
 * Gives the face offsets as a const pointer to `int32_t[count]`, count = face count + 1: face f
 * is `indices[offsets[f] .. offsets[f + 1]]` of `decayfab_mesh_face_indices`, and
 * `offsets[0]` = 0. Works for any face degrees. Valid until the mesh is freed.
 */
int32_t decayfab_mesh_face_offsets(const struct decayfab_mesh *mesh,
                                   const int32_t **out_offsets,
                                   size_t *out_count);

/**
 * Gives the vertex indices of all faces, one face after another, each counter-clockwise, as a
 * const pointer to `int32_t[count]` (see `decayfab_mesh_face_offsets`). Valid until the mesh is freed.
 */
int32_t decayfab_mesh_face_indices(const struct decayfab_mesh *mesh,
                                   const int32_t **out_indices,
                                   size_t *out_count);

/**
 * Copies the edges as vertex pairs into a caller buffer `int32_t[capacity]`: edge e is
 * (`buffer[2e]`, `buffer[2e + 1]`); edge numbers are those of the quadrangulation report.
 * `*out_len` receives the number of integers (2 × edge count), also with
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL; `buffer` may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_mesh_copy_edges(const struct decayfab_mesh *mesh,
                                 int32_t *buffer,
                                 size_t capacity,
                                 size_t *out_len);

/**
 * Copies the face degree histogram into a caller buffer `size_t[capacity]`: `buffer[d]` is the
 * number of faces with d vertices (entries 0 to 2 are 0). `*out_len` receives the histogram
 * length (largest degree + 1, or 0 without faces), also with DECAYFAB_ERROR_BUFFER_TOO_SMALL;
 * `buffer` may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_mesh_face_degree_histogram(const struct decayfab_mesh *mesh,
                                            size_t *buffer,
                                            size_t capacity,
                                            size_t *out_len);

/**
 * Checks every invariant of the mesh (half-edge consistency, manifold vertices, faces of degree
 * ≥ 3 without repeats, counter-clockwise faces, the planar Euler relation) and gives a const
 * pointer to its report (valid until the mesh is freed). Meshes made through this API are
 * checked when they are made, so a failure means a bug in decayfab: it returns
 * DECAYFAB_ERROR_INTERNAL with a message saying which invariant broke, and writes nothing.
 */
int32_t decayfab_mesh_validate(const struct decayfab_mesh *mesh,
                               const struct decayfab_mesh_report **out_report);

/**
 * Reads a mesh from a Wavefront OBJ file at the UTF-8 `path`: `v x y [z]` lines (z absent or
 * 0: planar meshes only), `f` lines of any degree with 1-based or negative (relative) indices,
 * `f 1/2/3` forms accepted, other statements ignored. Errors: IO (cannot read), FORMAT (bad
 * number, z ≠ 0, bad index, not a valid mesh; the message names the path and line).
 */
int32_t decayfab_mesh_read_obj(const char *path, struct decayfab_mesh **out_mesh);

/**
 * Reads a mesh from an OFF file at the UTF-8 `path` (z must be 0; polygons of any degree).
 * Errors: IO, FORMAT (the message names the path and line).
 */
int32_t decayfab_mesh_read_off(const char *path, struct decayfab_mesh **out_mesh);

/**
 * Writes the mesh as Wavefront OBJ (z = 0; numbers in shortest round-trip form, so reading it
 * back gives the same positions bit for bit) to the UTF-8 `path`. Errors: IO.
 */
int32_t decayfab_mesh_write_obj(const struct decayfab_mesh *mesh, const char *path);

/**
 * Writes the mesh as OFF (z = 0, exact round trip) to the UTF-8 `path`. Errors: IO.
 */
int32_t decayfab_mesh_write_off(const struct decayfab_mesh *mesh, const char *path);

/**
 * Writes an SVG preview of the mesh over `shape` (faces tinted by degree: triangles, quads,
 * other polygons; edges `stroke_width_mm` > 0 wide) to the UTF-8 `path` (user unit 1 mm, +y up).
 * Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT (width ≤ 0), NON_FINITE, IO.
 */
int32_t decayfab_mesh_write_svg(const struct decayfab_mesh *mesh,
                                const struct decayfab_shape *shape,
                                double stroke_width_mm,
                                const char *path);

/**
 * Loads a PNG, JPEG or TIFF photo (8 or 16 bit, grey or colour, any alpha) from the UTF-8
 * `path`, taken at `mm_per_px` (> 0, the caller's calibration of the photo).
 *
 * - grey g = v/255 (8 bit) or v/65535 (16 bit); colour: Rec. 709 luma of the stored channels;
 * - `alpha`: `DECAYFAB_ALPHA_IGNORE` (drop it) or `DECAYFAB_ALPHA_OVER_BACKGROUND` (composite
 *   over the grey `alpha_background` in [0, 1]; ignored otherwise);
 * - `out_image`: receives a new handle; free it with `decayfab_grey_image_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (unknown `alpha`, bad UTF-8, pitch ≤ 0);
 * NON_FINITE; OUT_OF_RANGE (`alpha_background`, more than 2^26 pixels); IO (cannot read);
 * FORMAT (not a supported, valid, non-empty image).
 */
int32_t decayfab_grey_image_new_file(const char *path,
                                     double mm_per_px,
                                     uint32_t alpha,
                                     double alpha_background,
                                     struct decayfab_grey_image **out_image);

/**
 * Like `decayfab_grey_image_new_file` for an encoded file already in memory
 * (`bytes[length]`, borrowed for the call only; errors name `<memory>`).
 */
int32_t decayfab_grey_image_new_memory(const uint8_t *bytes,
                                       size_t length,
                                       double mm_per_px,
                                       uint32_t alpha,
                                       double alpha_background,
                                       struct decayfab_grey_image **out_image);

/**
 * Creates an image from an interleaved integer pixel buffer, row-major, row 0 at the top:
 * `uint8_t[width * height * c]` with `bits` = 8, or `uint16_t[width * height * c]` with
 * `bits` = 16, c = `channels` (`DECAYFAB_CHANNELS_*`, whose values are the channel counts).
 * g = v/255 or v/65535; colour becomes Rec. 709 luma; `alpha` and `alpha_background` as in
 * `decayfab_grey_image_new_file`. The buffer is copied; `mm_per_px` > 0.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (zero width or height, unknown `bits`, `channels`
 * or `alpha`, pitch ≤ 0); NON_FINITE; OUT_OF_RANGE (more than 2^26 pixels, `alpha_background`
 * outside [0, 1]).
 */
int32_t decayfab_grey_image_new_pixels(const void *pixels,
                                       uint32_t width,
                                       uint32_t height,
                                       uint32_t bits,
                                       uint32_t channels,
                                       double mm_per_px,
                                       uint32_t alpha,
                                       double alpha_background,
                                       struct decayfab_grey_image **out_image);

/**
 * Creates an image from grey values `double[width * height]` (row-major, row 0 at the top,
 * any finite values; copied) at `mm_per_px` (> 0). The metric scales with the values' square.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (zero width or height, pitch ≤ 0); NON_FINITE
 * (names `values[i]`); OUT_OF_RANGE (more than 2^26 pixels).
 */
int32_t decayfab_grey_image_new_values(const double *values,
                                       uint32_t width,
                                       uint32_t height,
                                       double mm_per_px,
                                       struct decayfab_grey_image **out_image);

/**
 * Releases an image (NULL is a no-op).
 */
void decayfab_grey_image_free(struct decayfab_grey_image *image);

/**
 * Creates a copy of `image` whose lower-left corner is at (`min_x`, `min_y`) mm (to measure
 * regions given in another frame, e.g. the print bed). Errors: NULL_ARGUMENT, INVALID_HANDLE,
 * NON_FINITE.
 */
int32_t decayfab_grey_image_with_origin(const struct decayfab_grey_image *image,
                                        double min_x,
                                        double min_y,
                                        struct decayfab_grey_image **out_image);

/**
 * Writes the width and height in pixels to `out_width` and `out_height` (neither NULL).
 */
int32_t decayfab_grey_image_size(const struct decayfab_grey_image *image,
                                 uint32_t *out_width,
                                 uint32_t *out_height);

/**
 * Writes the pitch, mm per pixel (square pixels), to `out_mm_per_px`.
 */
int32_t decayfab_grey_image_mm_per_px(const struct decayfab_grey_image *image, double *out_mm_per_px);

/**
 * Writes the rectangle the image covers as `double[4]` = {min_x, min_y, max_x, max_y} (mm).
 */
int32_t decayfab_grey_image_bounds(const struct decayfab_grey_image *image, double *out_bounds);

/**
 * Writes a pointer to the grey values (`double[width * height]`, row-major, row 0 at the top)
 * to `out_values` and their count to `out_count`. The array belongs to the image: valid until
 * it is freed; do not write to it.
 */
int32_t decayfab_grey_image_values(const struct decayfab_grey_image *image,
                                   const double **out_values,
                                   size_t *out_count);

/**
 * Creates `image` resampled to `mm_per_px` (> 0) by area averaging: ⌊W·p/p'⌋ × ⌊H·p/p'⌋
 * pixels anchored at the top-left corner (a box filter: resample well below the finest
 * pattern scale). Errors: INVALID_ARGUMENT / NON_FINITE (`mm_per_px`); OUT_OF_RANGE (a pitch
 * so coarse that no whole pixel fits, or more than 2^26 output pixels).
 */
int32_t decayfab_grey_image_resample(const struct decayfab_grey_image *image,
                                     double mm_per_px,
                                     struct decayfab_grey_image **out_image);

/**
 * Creates `image` blurred by a Gaussian of standard deviation `sigma_mm` (mm, ≥ 0; 0 copies).
 * Same size, pitch and position. Errors: INVALID_ARGUMENT (negative), NON_FINITE,
 * OUT_OF_RANGE (a kernel wider than the library's limit).
 */
int32_t decayfab_grey_image_blur(const struct decayfab_grey_image *image,
                                 double sigma_mm,
                                 struct decayfab_grey_image **out_image);

/**
 * Writes the image as a grey PNG to the UTF-8 `path`: `bits` = 8 (round(255·clamp(g, 0, 1)))
 * or 16 (round(65535·clamp(g, 0, 1)); reading it back at the same pitch reproduces g to
 * 1/65535). Deterministic bytes. Errors: NULL_ARGUMENT, INVALID_ARGUMENT (`bits`), IO.
 */
int32_t decayfab_grey_image_write_png(const struct decayfab_grey_image *image,
                                      const char *path,
                                      uint32_t bits);

/**
 * Fills `*options` with the metric defaults.
 */
int32_t decayfab_metric_options_default(struct decayfab_metric_options *options);

/**
 * Measures the metric over the whole (resampled) image.
 *
 * - `image`: the photo or rendering (borrowed); `options`: NULL = defaults;
 * - `progress`, `user_data`: optional progress and cancellation (see `decayfab_progress_fn`);
 * - `out_measurement`: caller-allocated, `struct_size` set; written only on success.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT (unknown enum, wrong struct_size,
 * a noise patch outside the image or holding no pixel centre, σ below half a pixel);
 * NON_FINITE; OUT_OF_RANGE (resampling pitch); CANCELLED.
 */
int32_t decayfab_metric_measure_whole(const struct decayfab_grey_image *image,
                                      const struct decayfab_metric_options *options,
                                      decayfab_progress_fn progress,
                                      void *user_data,
                                      struct decayfab_measurement *out_measurement);

/**
 * Measures the metric over the axis-aligned rectangle (`min_x`, `min_y`, `width_mm`,
 * `height_mm`) in mm, in the image's frame: the pixels whose centres lie in it. The rectangle
 * must lie inside the image and hold a pixel centre (INVALID_ARGUMENT naming `roi` otherwise,
 * not clipped). Other arguments and errors as `decayfab_metric_measure_whole`.
 */
int32_t decayfab_metric_measure_rect(const struct decayfab_grey_image *image,
                                     double min_x,
                                     double min_y,
                                     double width_mm,
                                     double height_mm,
                                     const struct decayfab_metric_options *options,
                                     decayfab_progress_fn progress,
                                     void *user_data,
                                     struct decayfab_measurement *out_measurement);

/**
 * Measures the metric over the polygon with holes `shape` (mm, image frame; borrowed): the
 * pixels whose centres it contains. Its bounding box must lie inside the image. Other
 * arguments and errors as `decayfab_metric_measure_whole`.
 */
int32_t decayfab_metric_measure_shape(const struct decayfab_grey_image *image,
                                      const struct decayfab_shape *shape,
                                      const struct decayfab_metric_options *options,
                                      decayfab_progress_fn progress,
                                      void *user_data,
                                      struct decayfab_measurement *out_measurement);

/**
 * Measures the metric over the sample outline `outline` (mm, image frame; borrowed) eroded by
 * `margin_mm` (≥ 0): the pixel centres inside it at least `margin_mm` from its boundary, holes
 * included. Use a margin on sparse grids, where the outline itself dominates m. Errors as
 * `decayfab_metric_measure_whole`, plus INVALID_ARGUMENT for a negative margin or one that
 * erodes the whole outline.
 */
int32_t decayfab_metric_measure_eroded(const struct decayfab_grey_image *image,
                                       const struct decayfab_shape *outline,
                                       double margin_mm,
                                       const struct decayfab_metric_options *options,
                                       decayfab_progress_fn progress,
                                       void *user_data,
                                       struct decayfab_measurement *out_measurement);

/**
 * Fills `*options` with the decay defaults (through-origin fit, m̃).
 */
int32_t decayfab_decay_options_default(struct decayfab_decay_options *options);

/**
 * Fits an exponential decay to one sample's series.
 *
 * - `times_s`, `values`: `double[count]` each, times in s (finite, strictly increasing),
 *   values > 0 (m, m/A or m̃ of the photo taken at each time); `count` ≥ 2;
 * - `options`: NULL = defaults;
 * - `out_fit`: caller-allocated, `struct_size` set;
 * - `out_ratios`: `double[count]` receiving the normalised values q(tᵢ)/q(t₀), or NULL.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (fewer than 2 points, times not increasing, a
 * value ≤ 0 — naming `times_s[i]` / `values[i]` —, unknown enum, wrong struct_size);
 * NON_FINITE; OUT_OF_RANGE (count above 2^31 − 1).
 */
int32_t decayfab_decay_fit(const double *times_s,
                           const double *values,
                           size_t count,
                           const struct decayfab_decay_options *options,
                           struct decayfab_exponential_fit *out_fit,
                           double *out_ratios);

/**
 * Writes the CSV of several series (one row per photo:
 * `sample,time_s,time_h,<quantity>,ratio,fitted_ratio`, each series fitted) NUL-terminated
 * into the caller's `buffer` of `capacity` bytes.
 *
 * - series: `names[series_count]` (UTF-8, quoted in the CSV when they hold `,` or `"`),
 *   `counts[series_count]` (points per series, ≥ 2), and `times_s`, `values` holding every
 *   series one after another (`double[sum(counts)]` each, as in `decayfab_decay_fit`);
 * - `options`: NULL = defaults; `out_len` (not NULL): the text length without the NUL, also
 *   when the buffer is too small; `buffer` may be NULL with `capacity` 0 to ask the size.
 *
 * Errors: as `decayfab_decay_fit` (messages name the series), BUFFER_TOO_SMALL.
 */
int32_t decayfab_decay_series_csv(const char *const *names,
                                  const size_t *counts,
                                  size_t series_count,
                                  const double *times_s,
                                  const double *values,
                                  const struct decayfab_decay_options *options,
                                  char *buffer,
                                  size_t capacity,
                                  size_t *out_len);

/**
 * Fills `*options` with the plot defaults (hours, fits shown, 110 × 80 mm, 5 px/mm, no
 * title, the m̃ ratio label).
 */
int32_t decayfab_plot_options_default(struct decayfab_plot_options *options);

/**
 * Writes a plot of several decay series (normalised values q/q₀ against time, and their fits)
 * as SVG to the UTF-8 `path`. Series arguments as in `decayfab_decay_series_csv`; `options`
 * and `plot_options`: NULL = defaults. Errors: as `decayfab_decay_series_csv`, plus
 * OUT_OF_RANGE (panel size, PNG resolution) and IO.
 */
int32_t decayfab_decay_plot_write_svg(const char *path,
                                      const char *const *names,
                                      const size_t *counts,
                                      size_t series_count,
                                      const double *times_s,
                                      const double *values,
                                      const struct decayfab_decay_options *options,
                                      const struct decayfab_plot_options *plot_options);

/**
 * Like `decayfab_decay_plot_write_svg`, rasterised to an RGB PNG at
 * `plot_options->png_px_per_mm`.
 */
int32_t decayfab_decay_plot_write_png(const char *path,
                                      const char *const *names,
                                      const size_t *counts,
                                      size_t series_count,
                                      const double *times_s,
                                      const double *values,
                                      const struct decayfab_decay_options *options,
                                      const struct decayfab_plot_options *plot_options);

/**
 * Fills `*options` with the render defaults.
 */
int32_t decayfab_render_options_default(struct decayfab_render_options *options);

/**
 * Renders beads laid along polylines over a pectin film into a new grey image.
 *
 * - `points_xy`: `double[2 * point_count]`, mm; `offsets`: `uint32_t[offset_count]` in CSR
 *   form (offset_count = polylines + 1, offsets[0] = 0, non-decreasing, last = point_count;
 *   polyline k is points offsets[k] .. offsets[k+1] − 1; one point is a dot);
 * - the region the image covers, mm: (`region_min_x`, `region_min_y`, `region_width_mm`,
 *   `region_height_mm`); the image is ⌈width / p⌉ × ⌈height / p⌉ pixels, its top-left corner
 *   at the region's top-left corner;
 * - `options`: NULL = defaults; `progress`, `user_data`: optional; `out_image`: new handle.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (bad offsets, region or options); NON_FINITE;
 * OUT_OF_RANGE (coordinates, more than 2^26 pixels, layers); CANCELLED.
 */
int32_t decayfab_render_deposition(const double *points_xy,
                                   size_t point_count,
                                   const uint32_t *offsets,
                                   size_t offset_count,
                                   double region_min_x,
                                   double region_min_y,
                                   double region_width_mm,
                                   double region_height_mm,
                                   const struct decayfab_render_options *options,
                                   decayfab_progress_fn progress,
                                   void *user_data,
                                   struct decayfab_grey_image **out_image);

/**
 * Renders every extrusion segment of every layer of `toolpath` (borrowed) once over the film
 * (`options->layers` is ignored). Region, options, progress, output and errors as
 * `decayfab_render_deposition`, plus INVALID_HANDLE.
 */
int32_t decayfab_render_toolpath(const struct decayfab_toolpath *toolpath,
                                 double region_min_x,
                                 double region_min_y,
                                 double region_width_mm,
                                 double region_height_mm,
                                 const struct decayfab_render_options *options,
                                 decayfab_progress_fn progress,
                                 void *user_data,
                                 struct decayfab_grey_image **out_image);

/**
 * Creates a calibration from `count` ≥ 2 measured pairs (`xs[i]`, `ys[i]`), any order of x.
 *
 * - `abscissa`: `DECAYFAB_ABSCISSA_*`, what `xs` holds (spacing mm or L 1/mm, > 0);
 * - `response`: `DECAYFAB_RESPONSE_*`, what `ys` holds (half-life s or rate 1/s, > 0);
 * - `strand_families`: `DECAYFAB_STRANDS_ONE` or `DECAYFAB_STRANDS_TWO` (L = families / s);
 * - `interpolation`: `DECAYFAB_INTERPOLATION_*`;
 * - `out_calibration`: new handle, free with `decayfab_calibration_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_ARGUMENT (unknown enum, fewer than 2 pairs, repeated x, a
 * half-life not strictly monotone in L, a value ≤ 0); NON_FINITE; OUT_OF_RANGE (count).
 */
int32_t decayfab_calibration_new(uint32_t abscissa,
                                 const double *xs,
                                 uint32_t response,
                                 const double *ys,
                                 size_t count,
                                 uint32_t strand_families,
                                 uint32_t interpolation,
                                 struct decayfab_calibration **out_calibration);

/**
 * Releases a calibration (NULL is a no-op).
 */
void decayfab_calibration_free(struct decayfab_calibration *calibration);

/**
 * Writes the calibrated half-life (s) at path length per area `length_density` (1/mm) to
 * `out_half_life_s`. Errors: OUT_OF_RANGE outside the calibrated L range (the message gives
 * it); NON_FINITE; NULL_ARGUMENT; INVALID_HANDLE.
 */
int32_t decayfab_calibration_half_life_at_length_density(const struct decayfab_calibration *calibration,
                                                         double length_density,
                                                         double *out_half_life_s);

/**
 * Writes the calibrated half-life (s) at line spacing `spacing_mm` (mm, > 0) to
 * `out_half_life_s`. Errors: OUT_OF_RANGE outside the calibrated spacing range, otherwise as
 * `decayfab_calibration_half_life_at_length_density`.
 */
int32_t decayfab_calibration_half_life_at_spacing(const struct decayfab_calibration *calibration,
                                                  double spacing_mm,
                                                  double *out_half_life_s);

/**
 * The inverse: writes the L (1/mm) whose calibrated half-life is `half_life_s` (s) to
 * `out_length_density`. Errors: OUT_OF_RANGE outside the calibrated half-life range.
 */
int32_t decayfab_calibration_length_density_at_half_life(const struct decayfab_calibration *calibration,
                                                         double half_life_s,
                                                         double *out_length_density);

/**
 * The inverse as a spacing: writes the line spacing (mm) whose calibrated half-life is
 * `half_life_s` (s) to `out_spacing_mm`. Errors: OUT_OF_RANGE outside the calibrated range.
 */
int32_t decayfab_calibration_spacing_at_half_life(const struct decayfab_calibration *calibration,
                                                  double half_life_s,
                                                  double *out_spacing_mm);

/**
 * Writes the calibrated ranges as `double[4]` = {half-life min (s), half-life max (s),
 * spacing min (mm), spacing max (mm)} to `out_ranges`.
 */
int32_t decayfab_calibration_ranges(const struct decayfab_calibration *calibration, double *out_ranges);

/**
 * Creates the material density realising a wanted half-life map (design for decay): the
 * wanted half-life at x is t(x) = `half_life_min_s` + ρ(x)·(`half_life_max_s` −
 * `half_life_min_s`) with ρ from `map` (clamped to [0, 1]; white = `half_life_max_s`; min >
 * max is allowed), and L(x) is the calibrated density of t(x); the spacing range is the
 * calibrated one. `calibration` and `map` are borrowed (the material keeps what it needs, so
 * they may be freed). The result feeds `decayfab_pipeline_run` like `decayfab_material_new`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; NON_FINITE; OUT_OF_RANGE (a bound outside the
 * calibrated half-life range, naming `half_life_min_s` / `half_life_max_s`).
 */
int32_t decayfab_material_new_decay_design(const struct decayfab_calibration *calibration,
                                           const struct decayfab_map *map,
                                           double half_life_min_s,
                                           double half_life_max_s,
                                           struct decayfab_material **out_material);

/**
 * Fills `*options` with the pipeline defaults: medial pattern, LBG dithering with seed 0,
 * alignment on, matching quads, straight-MST tour, no length target, 2 layers of 1 mm, no
 * extra pass, 83.33 mm/s, 40 PSI, fidelity at 10 mm cells.
 */
int32_t decayfab_pipeline_options_default(struct decayfab_pipeline_options *options);

/**
 * Runs every stage — dithering, triangulation, alignment, quadrangulation, pattern graph,
 * tour, toolpath — on `shape` with the material density `material` and the direction field
 * `field`, with a material-budget loop when `options->pattern_length_mm` is set.
 *
 * - `shape`, `material`: the part and its material density (decayfab_material_new).
 * - `field`: the direction the strands follow; NULL = a constant 0° field (strands along x
 *   and y), the field of the paper's samples.
 * - `options`: NULL for the defaults.
 * - `progress`, `user_data`: optional progress callback over the whole run (see
 *   decayfab_progress_fn).
 * - `out_result`: receives the new handle; free it with `decayfab_pipeline_result_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT / NON_FINITE / OUT_OF_RANGE naming the
 * bad `options.<field>` (struct_size, enums, flags, numbers) or the stage input that failed;
 * OUT_OF_RANGE when the spacing asks for more than 10^7 points; CANCELLED.
 */
int32_t decayfab_pipeline_run(const struct decayfab_shape *shape,
                              const struct decayfab_material *material,
                              const struct decayfab_field *field,
                              const struct decayfab_pipeline_options *options,
                              decayfab_progress_fn progress,
                              void *user_data,
                              struct decayfab_pipeline_result **out_result);

/**
 * Releases a pipeline result (NULL is a no-op). Handles obtained from it stay valid.
 */
void decayfab_pipeline_result_free(struct decayfab_pipeline_result *result);

/**
 * Creates a new handle holding a copy of the dithered points; free it with decayfab_points_free.
 */
int32_t decayfab_pipeline_result_points(const struct decayfab_pipeline_result *result,
                                        struct decayfab_points **out_handle);

/**
 * Creates a new handle holding a copy of the triangle mesh (before alignment); free it with
 * decayfab_mesh_free.
 */
int32_t decayfab_pipeline_result_triangle_mesh(const struct decayfab_pipeline_result *result,
                                               struct decayfab_mesh **out_handle);

/**
 * Creates a new handle holding a copy of the aligned triangle mesh (the triangle mesh itself
 * when alignment was off); free it with decayfab_mesh_free.
 */
int32_t decayfab_pipeline_result_aligned_mesh(const struct decayfab_pipeline_result *result,
                                              struct decayfab_mesh **out_handle);

/**
 * Creates a new handle holding a copy of the quad-dominant mesh; free it with decayfab_mesh_free.
 */
int32_t decayfab_pipeline_result_quad_mesh(const struct decayfab_pipeline_result *result,
                                           struct decayfab_mesh **out_handle);

/**
 * Creates a new handle holding a copy of the pattern graph; free it with decayfab_graph_free.
 */
int32_t decayfab_pipeline_result_graph(const struct decayfab_pipeline_result *result,
                                       struct decayfab_graph **out_handle);

/**
 * Creates a new handle holding a copy of the tour; free it with decayfab_tour_free.
 */
int32_t decayfab_pipeline_result_tour(const struct decayfab_pipeline_result *result,
                                      struct decayfab_tour **out_handle);

/**
 * Creates a new handle holding a copy of the toolpath; free it with decayfab_toolpath_free.
 */
int32_t decayfab_pipeline_result_toolpath(const struct decayfab_pipeline_result *result,
                                          struct decayfab_toolpath **out_handle);

/**
 * Fills `*out_metrics` with the run's metrics; `out_metrics->struct_size` must be set by the
 * caller (an older, smaller struct gets the fields it knows).
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for an unknown struct_size.
 */
int32_t decayfab_pipeline_result_metrics(const struct decayfab_pipeline_result *result,
                                         struct decayfab_pipeline_metrics *out_metrics);

/**
 * Copies the run's JSON report NUL-terminated into the caller's `char buffer[capacity]`: the
 * toolpath document of decayfab_toolpath_write_json (toolpath metrics per layer, toolpath
 * options, tour metrics) plus a "pipeline" object (counts, pattern length and target, budget
 * runs, degree histogram, quad report, alignment summary, fidelity). `*out_len` receives the
 * length in bytes without the NUL, also when the buffer is too small (then
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL: `*out_len + 1` bytes are needed, nothing else is written);
 * `buffer` may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_pipeline_result_report_json(const struct decayfab_pipeline_result *result,
                                             char *buffer,
                                             size_t capacity,
                                             size_t *out_len);

/**
 * Writes the run's JSON report (as decayfab_pipeline_result_report_json) to the UTF-8 `path`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a path that is not UTF-8; IO.
 */
int32_t decayfab_pipeline_result_write_report_json(const struct decayfab_pipeline_result *result,
                                                   const char *path);

/**
 * Gives the sample's short name ("point", "line", "gyroid" or "image") as a static
 * NUL-terminated string (never freed).
 */
int32_t decayfab_sample_name(uint32_t sample_id, const char **out_name);

/**
 * Creates the sample's shape, the 150 × 150 mm square with its corner at the origin; free it
 * with decayfab_shape_free.
 */
int32_t decayfab_sample_shape(uint32_t sample_id, struct decayfab_shape **out_shape);

/**
 * Creates the sample's density map ρ (point: centre, radius 106.07 mm; line: y = 75 mm, radius
 * 75 mm; gyroid: period 75 mm; image: a procedural 256 × 256 image, white within ~25 mm of the
 * edge); free it with decayfab_map_free.
 */
int32_t decayfab_sample_map(uint32_t sample_id, struct decayfab_map **out_map);

/**
 * Creates the sample's material density: its map over the spacing range 2–30 mm, two strand
 * families; free it with decayfab_material_free.
 */
int32_t decayfab_sample_material(uint32_t sample_id, struct decayfab_material **out_material);

/**
 * Creates the direction field the samples are printed with (constant 0°: strands along x and
 * y); free it with decayfab_field_free.
 */
int32_t decayfab_sample_field(uint32_t sample_id, struct decayfab_field **out_field);

/**
 * Writes the printed length the paper reports for the sample (bounding-box pass of 600 mm
 * included) to `out_paper_length_mm`, and the pattern length alone (paper length − 600 mm, the
 * pipeline's target) to `out_pattern_length_mm`.
 */
int32_t decayfab_sample_lengths(uint32_t sample_id,
                                double *out_paper_length_mm,
                                double *out_pattern_length_mm);

/**
 * Fills `*options` as the paper prints the sample: the pipeline defaults with the sample's
 * pattern length as the target and a bounding-box pass (as decayfab's main job). Run it with
 * the sample's shape, material and field.
 */
int32_t decayfab_sample_pipeline_options(uint32_t sample_id, struct decayfab_pipeline_options *options);

/**
 * Fills `*options` with the quadrangulation defaults (matching, maximum cardinality, 10-pair
 * exchanges, delta_weight 2, min_quality 0).
 */
int32_t decayfab_quad_options_default(struct decayfab_quad_options *options);

/**
 * Pairs the triangles of `mesh` into strictly convex quads by removing one diagonal per pair,
 * preferring diagonals that lie across `field` (other faces are kept as they are).
 *
 * - `mesh`: a triangle or mixed mesh; `field`: the cross field (for the medial pattern, the
 *   field rotated by 45°, as for `decayfab_align`).
 * - `options`: NULL for the defaults; `progress`, `user_data`: progress callback (NULL: none).
 * - `out_mesh`: receives the quad-dominant mesh (vertices keep their numbers, faces are
 *   renumbered); it holds the report (`decayfab_mesh_quad_report`), the removed edges
 *   (`decayfab_mesh_quad_removed_edges`) and the input mesh's target spacing. Free it with
 *   `decayfab_mesh_free`. An all-quad result needs an even number of triangles
 *   (triangulation option `even_boundary`) and is not guaranteed: check `leftover_triangles`.
 *
 * Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT (unknown enum, bad flag or
 * struct_size), OUT_OF_RANGE (an option; the message names `options.<field>`), NON_FINITE (the
 * field is not finite at an edge midpoint), CANCELLED.
 */
int32_t decayfab_quadrangulate(const struct decayfab_mesh *mesh,
                               const struct decayfab_field *field,
                               const struct decayfab_quad_options *options,
                               decayfab_progress_fn progress,
                               void *user_data,
                               struct decayfab_mesh **out_mesh);

/**
 * Gives a const pointer to the report of the quadrangulation that made `mesh` (valid until the
 * mesh is freed). Fails with INVALID_ARGUMENT for a mesh not made by `decayfab_quadrangulate`.
 */
int32_t decayfab_mesh_quad_report(const struct decayfab_mesh *mesh,
                                  const struct decayfab_quad_report **out_report);

/**
 * Gives the edges of the input mesh that the quadrangulation removed (one diagonal per quad,
 * ascending edge numbers as in `decayfab_mesh_copy_edges` of the input mesh) as a const pointer
 * to `int32_t[count]`, valid until the mesh is freed. Fails with INVALID_ARGUMENT for a mesh
 * not made by `decayfab_quadrangulate`.
 */
int32_t decayfab_mesh_quad_removed_edges(const struct decayfab_mesh *mesh,
                                         const int32_t **out_edges,
                                         size_t *out_count);

/**
 * Creates a shape from an outer ring and hole rings.
 *
 * - `outer_xy`: `double[2 * outer_count]`, interleaved x, y in mm; any orientation; a closing
 *   point equal to the first is optional; at least 3 distinct points.
 * - `holes_xy`: all hole rings one after another, `double[2 * sum(hole_counts)]` (NULL if
 *   `hole_count` is 0); `hole_counts`: `size_t[hole_count]`, the points of each hole.
 * - `out_shape`: receives the new handle; free it with `decayfab_shape_free`.
 *
 * Errors: NULL_ARGUMENT; NON_FINITE (names the coordinate index); INVALID_ARGUMENT for fewer
 * than 3 distinct points, zero area, self-intersection, a hole outside the outer ring or two
 * holes overlapping (the message names the ring and edges); OUT_OF_RANGE above 2^24 ring points.
 */
int32_t decayfab_shape_new(const double *outer_xy,
                           size_t outer_count,
                           const double *holes_xy,
                           const size_t *hole_counts,
                           size_t hole_count,
                           struct decayfab_shape **out_shape);

/**
 * Creates the axis-aligned rectangle with corner (`min_x`, `min_y`) and size
 * `width` × `height` (mm, both > 0). The paper's samples are 150 × 150 mm at the origin.
 */
int32_t decayfab_shape_new_rectangle(double min_x,
                                     double min_y,
                                     double width,
                                     double height,
                                     struct decayfab_shape **out_shape);

/**
 * Creates a regular `segments`-gon (3 ≤ segments ≤ 2^20) inscribed in the circle of centre
 * (`center_x`, `center_y`) and `radius` (mm, > 0).
 */
int32_t decayfab_shape_new_circle(double center_x,
                                  double center_y,
                                  double radius,
                                  uint32_t segments,
                                  struct decayfab_shape **out_shape);

/**
 * Releases a shape (NULL is a no-op). Handles built from it stay valid.
 */
void decayfab_shape_free(struct decayfab_shape *shape);

/**
 * Writes the shape's area (mm², holes subtracted) to `out_area_mm2`.
 */
int32_t decayfab_shape_area(const struct decayfab_shape *shape, double *out_area_mm2);

/**
 * Writes the total length of all rings (mm) to `out_perimeter_mm`.
 */
int32_t decayfab_shape_perimeter(const struct decayfab_shape *shape, double *out_perimeter_mm);

/**
 * Writes the bounding box as `double[4]` = {min_x, min_y, max_x, max_y} (mm) to `out_bounds`.
 */
int32_t decayfab_shape_bounds(const struct decayfab_shape *shape, double *out_bounds);

/**
 * Writes the number of rings (1 + number of holes) to `out_count`.
 */
int32_t decayfab_shape_ring_count(const struct decayfab_shape *shape, size_t *out_count);

/**
 * Gives ring `ring` (0 = outer, counter-clockwise; k ≥ 1 = hole k − 1, clockwise) as a const
 * pointer to `double[2 * count]` (x, y in mm, no closing point), valid until the shape is freed.
 */
int32_t decayfab_shape_ring(const struct decayfab_shape *shape,
                            size_t ring,
                            const double **out_xy,
                            size_t *out_count);

/**
 * For each of `count` points (`double xy[2 * count]`, mm) writes 1 if it lies inside the
 * shape (not in a hole) and 0 otherwise to `out_inside` (`int32_t[count]`).
 */
int32_t decayfab_shape_contains(const struct decayfab_shape *shape,
                                const double *xy,
                                size_t count,
                                int32_t *out_inside);

/**
 * For each of `count` points (`double xy[2 * count]`, mm) writes the signed distance to the
 * boundary (mm; negative inside the shape, positive outside or in a hole) to
 * `out_distance_mm` (`double[count]`).
 */
int32_t decayfab_shape_signed_distance(const struct decayfab_shape *shape,
                                       const double *xy,
                                       size_t count,
                                       double *out_distance_mm);

/**
 * Fills `*options` with the defaults (2 layers of 1 mm from 1 mm, no extra pass, no smoothing
 * or resampling, 83.33 mm/s, 40 PSI).
 */
int32_t decayfab_toolpath_options_default(struct decayfab_toolpath_options *options);

/**
 * Builds the printable toolpath of `tour` over `graph`: each circuit becomes a closed loop
 * through the vertex positions, ordered greedily from the start point, followed by the extra
 * pass, smoothed and resampled as asked, repeated per layer and joined by travel moves.
 *
 * - `graph` and `tour`: a tour made from this graph (checked).
 * - `shape`: gives the extra pass and the default start corner.
 * - `options`: NULL for the defaults.
 * - `progress`, `user_data`: optional progress callback (see decayfab_progress_fn).
 * - `out_toolpath`: receives the new handle; free it with `decayfab_toolpath_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT / NON_FINITE / OUT_OF_RANGE naming the
 * bad `options.<field>`, or a tour that is not a walk of the graph ("tour"); OUT_OF_RANGE above
 * 5·10^7 points; CANCELLED.
 */
int32_t decayfab_toolpath_new(const struct decayfab_graph *graph,
                              const struct decayfab_tour *tour,
                              const struct decayfab_shape *shape,
                              const struct decayfab_toolpath_options *options,
                              decayfab_progress_fn progress,
                              void *user_data,
                              struct decayfab_toolpath **out_toolpath);

/**
 * Releases a toolpath (NULL is a no-op).
 */
void decayfab_toolpath_free(struct decayfab_toolpath *toolpath);

/**
 * Writes the options the toolpath was built with to `*out_options` (`struct_size` set by the
 * caller; an older, smaller struct gets the fields it knows).
 */
int32_t decayfab_toolpath_options_get(const struct decayfab_toolpath *toolpath,
                                      struct decayfab_toolpath_options *out_options);

/**
 * Writes the number of points to `out_count`: the points of every segment of every layer in
 * print order, a point shared by two consecutive segments counted once per segment (the rows
 * of the CSV export).
 */
int32_t decayfab_toolpath_point_count(const struct decayfab_toolpath *toolpath, size_t *out_count);

/**
 * Gives the points as a const pointer to `double[3 * count]` (x, y, z in mm, z = the layer's
 * nozzle height), valid until the toolpath is freed; `*out_count` receives the point count.
 */
int32_t decayfab_toolpath_points(const struct decayfab_toolpath *toolpath,
                                 const double **out_xyz,
                                 size_t *out_count);

/**
 * Copies the points into the caller's `double xyz[capacity]` (x, y, z in mm). `*out_len`
 * receives the number of doubles, 3 · point count, also when the buffer is too small (then
 * DECAYFAB_ERROR_BUFFER_TOO_SMALL and nothing else is written); `xyz` may be NULL with
 * `capacity` 0 to ask for the size.
 */
int32_t decayfab_toolpath_copy_points(const struct decayfab_toolpath *toolpath,
                                      double *xyz,
                                      size_t capacity,
                                      size_t *out_len);

/**
 * Gives one per-point array (`array`: a `DECAYFAB_POINT_ARRAY_*` value) as a const pointer to
 * `int32_t[count]`, valid until the toolpath is freed; `*out_count` receives the point count.
 */
int32_t decayfab_toolpath_point_array(const struct decayfab_toolpath *toolpath,
                                      uint32_t array,
                                      const int32_t **out_values,
                                      size_t *out_count);

/**
 * Copies one per-point array (`array`: a `DECAYFAB_POINT_ARRAY_*` value) into the caller's
 * `int32_t values[capacity]`. `*out_len` receives the point count, also when the buffer is
 * too small (then DECAYFAB_ERROR_BUFFER_TOO_SMALL and nothing else is written); `values` may be
 * NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_toolpath_copy_point_array(const struct decayfab_toolpath *toolpath,
                                           uint32_t array,
                                           int32_t *values,
                                           size_t capacity,
                                           size_t *out_len);

/**
 * Fills `*out_metrics` with the toolpath's metrics; `out_metrics->struct_size` must be set by
 * the caller (an older, smaller struct gets the fields it knows).
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for an unknown struct_size.
 */
int32_t decayfab_toolpath_metrics_get(const struct decayfab_toolpath *toolpath,
                                      struct decayfab_toolpath_metrics *out_metrics);

/**
 * Fills `*out_metrics` with the metrics of layer `layer` (0 = bottom); `out_metrics->struct_size`
 * must be set by the caller.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; OUT_OF_RANGE for a layer ≥ the layer count;
 * INVALID_ARGUMENT for an unknown struct_size.
 */
int32_t decayfab_toolpath_layer_metrics_get(const struct decayfab_toolpath *toolpath,
                                            size_t layer,
                                            struct decayfab_layer_metrics *out_metrics);

/**
 * Fills `*options` with the defaults (straight MST, default start, Fleury limit 10^6 edges).
 */
int32_t decayfab_tour_options_default(struct decayfab_tour_options *options);

/**
 * Finds a tour over every edge of `graph`: one closed circuit per connected component (joined
 * by jumps), chosen by `options->algorithm` to turn as little as possible.
 *
 * - `graph`: every vertex of even degree ≤ 12 (isolated vertices are ignored).
 * - `options`: NULL for the defaults.
 * - `progress`, `user_data`: optional progress callback (see decayfab_progress_fn).
 * - `out_tour`: receives the new handle; free it with `decayfab_tour_free`.
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for a bad struct_size, enum or flag,
 * a vertex of odd degree (named), or a bad start vertex/edge; OUT_OF_RANGE for a degree above
 * 12 or Fleury above its edge limit; CANCELLED.
 */
int32_t decayfab_tour_new(const struct decayfab_graph *graph,
                          const struct decayfab_tour_options *options,
                          decayfab_progress_fn progress,
                          void *user_data,
                          struct decayfab_tour **out_tour);

/**
 * Releases a tour (NULL is a no-op). Toolpaths built from it stay valid.
 */
void decayfab_tour_free(struct decayfab_tour *tour);

/**
 * Fills `*out_metrics` with the tour's metrics; `out_metrics->struct_size` must be set by the
 * caller (an older, smaller struct gets the fields it knows).
 *
 * Errors: NULL_ARGUMENT; INVALID_HANDLE; INVALID_ARGUMENT for an unknown struct_size.
 */
int32_t decayfab_tour_metrics_get(const struct decayfab_tour *tour,
                                  struct decayfab_tour_metrics *out_metrics);

/**
 * Writes the number of steps (traversals; = the graph's edge count) to `out_count`.
 */
int32_t decayfab_tour_step_count(const struct decayfab_tour *tour, size_t *out_count);

/**
 * Gives the vertex sequence as a const pointer to `uint32_t[count]`, valid until the tour is
 * freed: `vertices[i]` is the vertex step i leaves from; each circuit closes back at its first
 * vertex (not repeated). `*out_count` receives the step count.
 */
int32_t decayfab_tour_vertices(const struct decayfab_tour *tour,
                               const uint32_t **out_vertices,
                               size_t *out_count);

/**
 * Gives the edge sequence as const pointers to `uint32_t[count]` each, valid until the tour is
 * freed: step i traverses edge `edges[i]`, from the edge's first vertex to its second when
 * `forward[i]` is 1, the other way when 0. `*out_count` receives the step count.
 */
int32_t decayfab_tour_steps(const struct decayfab_tour *tour,
                            const uint32_t **out_edges,
                            const uint32_t **out_forward,
                            size_t *out_count);

/**
 * Gives the circuit offsets as a const pointer to `uint32_t[count]`, count = circuits + 1,
 * valid until the tour is freed: circuit c is steps `offsets[c]` to `offsets[c + 1] − 1`.
 */
int32_t decayfab_tour_circuit_offsets(const struct decayfab_tour *tour,
                                      const uint32_t **out_offsets,
                                      size_t *out_count);

/**
 * Copies the vertex sequence (as `decayfab_tour_vertices`) into the caller's
 * `uint32_t vertices[capacity]`. `*out_len` receives the step count, also when the buffer is
 * too small (then DECAYFAB_ERROR_BUFFER_TOO_SMALL and nothing else is written); `vertices` may
 * be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_tour_copy_vertices(const struct decayfab_tour *tour,
                                    uint32_t *vertices,
                                    size_t capacity,
                                    size_t *out_len);

/**
 * Copies the edge sequence (as `decayfab_tour_steps`) into the caller's
 * `uint32_t edges[capacity]` and `uint32_t forward[capacity]`. `*out_len` receives the step
 * count, also when the buffers are too small (then DECAYFAB_ERROR_BUFFER_TOO_SMALL and nothing
 * else is written); both may be NULL with `capacity` 0 to ask for the size.
 */
int32_t decayfab_tour_copy_steps(const struct decayfab_tour *tour,
                                 uint32_t *edges,
                                 uint32_t *forward,
                                 size_t capacity,
                                 size_t *out_len);

/**
 * Fills `*options` with the triangulation defaults (resampled boundary, no parity split,
 * clearance 0.24, spacing AUTO).
 */
int32_t decayfab_triangulation_options_default(struct decayfab_triangulation_options *options);

/**
 * Constrained Delaunay triangulation of `points` plus the shape's boundary resampled at the
 * local target spacing, clipped to `shape`.
 *
 * - `shape`, `points`: handles (not modified).
 * - `material`: the target spacing's source with `DECAYFAB_SPACING_AUTO` or `_MATERIAL`; may be
 *   NULL (AUTO then uses the density the points were dithered for, exactly as the pipeline does).
 * - `options`: NULL for the defaults.
 * - `progress`, `user_data`: progress callback (NULL: none).
 * - `out_mesh`: receives the new triangle mesh (free it with `decayfab_mesh_free`); it holds
 *   the report (`decayfab_mesh_triangulation_report`), the vertex of each input point
 *   (`decayfab_mesh_sample_vertices`) and the target spacing, which `decayfab_align` uses by
 *   default. Vertex order is not input order.
 *
 * Errors: NULL_ARGUMENT, INVALID_HANDLE, INVALID_ARGUMENT (unknown enum value, bad flag or
 * struct_size, no spacing source, a spacing that is not finite and > 0 somewhere),
 * OUT_OF_RANGE (clearance, too many points or boundary vertices, coordinates beyond the
 * limits), NON_FINITE, CANCELLED.
 */
int32_t decayfab_triangulate(const struct decayfab_shape *shape,
                             const struct decayfab_points *points,
                             const struct decayfab_material *material,
                             const struct decayfab_triangulation_options *options,
                             decayfab_progress_fn progress,
                             void *user_data,
                             struct decayfab_mesh **out_mesh);

/**
 * Gives a const pointer to the report of the triangulation that made `mesh` (valid until the
 * mesh is freed). Fails with INVALID_ARGUMENT for a mesh not made by `decayfab_triangulate`.
 */
int32_t decayfab_mesh_triangulation_report(const struct decayfab_mesh *mesh,
                                           const struct decayfab_triangulation_report **out_report);

/**
 * Gives, for each point given to `decayfab_triangulate`, its vertex in `mesh` (−1 if it was
 * dropped) as a const pointer to `int32_t[count]`, count = the number of input points. Valid
 * until the mesh is freed. Fails with INVALID_ARGUMENT for a mesh not made by `decayfab_triangulate`.
 */
int32_t decayfab_mesh_sample_vertices(const struct decayfab_mesh *mesh,
                                      const int32_t **out_vertices,
                                      size_t *out_count);

/**
 * Plain Delaunay triangulation of `count` bare points (`double xy[2 * count]`, mm) over their
 * convex hull — no shape, no boundary resampling — the same engine as `decayfab_triangulate`.
 *
 * Mesh vertex k is the k-th distinct input point in input order (exact duplicates merge into
 * their first occurrence; `decayfab_mesh_sample_vertices` gives each input point's vertex and
 * the triangulation report counts the merged duplicates). Co-circular ties are broken by
 * construction order, not by CGAL's symbolic perturbation (both results are Delaunay).
 *
 * Errors: NULL_ARGUMENT; NON_FINITE or OUT_OF_RANGE naming `points[i]`; OUT_OF_RANGE above
 * 10^8 points; INVALID_ARGUMENT for fewer than 3 distinct points or all collinear; CANCELLED.
 */
int32_t decayfab_delaunay(const double *xy,
                          size_t count,
                          decayfab_progress_fn progress,
                          void *user_data,
                          struct decayfab_mesh **out_mesh);

#ifdef __cplusplus
}  /* extern "C" */
#endif  /* __cplusplus */

#endif  /* DECAYFAB_H */
