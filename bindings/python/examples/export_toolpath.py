"""Exports a density-graded toolpath the way a host design tool's script would (e.g. a Rhino 8
Python 3 script or a Grasshopper script component): take the inputs, run decayfab, write the
files the fabrication side picks up.

    python3 export_toolpath.py [OUT_DIR]        (default: out/python-export)

It runs the paper's point-source sample embedded in the library — a 150 x 150 mm square, dense
at the centre, sparse at the edges, printed with a bounding-box pass — through the whole
pipeline (dithering, triangulation, alignment, quads, pattern graph, tour, toolpath) and writes
    toolpath.svg    preview: pattern, pass, travel moves over the outline
    toolpath.csv    one row per toolpath point (layer, segment, kind, x, y, z, extrude, ...)
    toolpath.json   toolpath and tour metrics, per layer, with the options
    toolpath.gcode  G-code for a gantry extruder
    report.json     the pipeline's report (counts, lengths, fidelity, alignment)
    density.png     the density map over the shape (white = dense)
and prints the metrics. Progress goes to stderr.

Uses the installed decayfab package (pip install decayfab-*.whl) if there is one, else the
package of the source tree this file sits in; the package finds its library itself (the one
bundled in the wheel, $DECAYFAB_LIBRARY, or the system search: see decayfab/_loader.py).
"""

import os
import sys

try:
    import decayfab
except ImportError as e:
    if getattr(e, "name", None) != "decayfab":
        raise  # the package is there but failed to load its library: say so
    # Run from the source tree without installing: the package is one folder up.
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import decayfab


def progress(fraction):
    sys.stderr.write("\rpipeline {:5.1f}%".format(100 * fraction))
    if fraction >= 1:
        sys.stderr.write("\n")
    sys.stderr.flush()


def main(argv):
    out_dir = argv[1] if len(argv) > 1 else os.path.join("out", "python-export")
    os.makedirs(out_dir, exist_ok=True)
    print("decayfab {} ({})".format(decayfab.version_string(), decayfab.library_path))
    written = []
    try:
        with decayfab.Sample.point() as sample, sample.run(progress=progress) as result:
            for kind in ("svg", "csv", "json", "gcode"):
                path = os.path.join(out_dir, "toolpath." + kind)
                getattr(result, "write_" + kind)(path)
                written.append(path)
            path = os.path.join(out_dir, "report.json")
            result.write_report_json(path)
            written.append(path)
            path = os.path.join(out_dir, "density.png")
            sample.map.write_shape_preview_png(path, sample.shape, mm_per_px=0.5)
            written.append(path)
            m = result.metrics
            print("sample: {} (paper: {:.0f} mm printed, {:.0f} mm pattern)".format(
                sample.name, sample.paper_length_mm, sample.pattern_length_mm))
            print("pattern length: {:.1f} mm (target {:.1f} mm, error {:+.2%})".format(
                m["pattern_length_mm"], m["pattern_length_target_mm"], m["pattern_length_error"]))
            print("tour: {} jumps, {} self-crossings, mean turn {:.1f} deg".format(
                result.tour["jumps"], result.tour["self_crossings"], result.tour["average_turn_deg"]))
            print("toolpath: {} points, print time {:.0f} s".format(m["toolpath_points"], m["print_time_s"]))
    except decayfab.DecayfabError as e:
        print("decayfab failed: {}".format(e), file=sys.stderr)
        return 1
    for path in written:
        print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
