# r: decayfab
# The code of a Rhino 8 Grasshopper "Script" component (Python 3): paste it into the component,
# or point the component at this file. Rhino 8 installs the package named on the "# r:" line
# from PyPI; until decayfab is published there, install the wheel into Rhino's Python once:
#   <Rhino 8's Python>/python -m pip install decayfab-X.Y.Z-py3-none-<platform>.whl
# (RhinoCode's Python is under ~/.rhinocode/py39-rh8/ on Windows and macOS).
#
# Inputs (set their names, access and type hints on the component):
#   boundary   Curve, item access        the closed outline (mm, in the XY plane)
#   holes      Curve, list access        closed hole curves inside it (optional)
#   density    generic, item access      image file path (white = dense), a number in [0, 1],
#                                        or nothing (dense everywhere)
#   s_min      float, item access        bead spacing where the density is 1 (mm; default 1.5)
#   s_max      float, item access        bead spacing where the density is 0 (mm; default 6)
#   direction  generic, item access      strand angle in degrees, or a guide Curve (optional)
#   layers     int, item access          printed layers (default 2)
#   run        bool, item access         compute only when true (the pipeline takes seconds)
# Outputs:
#   toolpath   the toolpath, one Polyline per segment in print order
#   kinds      "pattern", "pass" or "travel", one per polyline
#   print_layer the print layer of each polyline (0 = bottom)
#   points     the dithered points (Point3d)
#   quad_mesh  the quad-dominant Mesh the pattern follows
#   gcode      G-code text (write it with a Panel's "Stream contents", or a file component)
#   metrics    the pipeline's metrics, one "name = value" line each
#   log        what happened (the library's message on failure)
#
# decayfab.grasshopper.toolpath_component holds the logic; scripts/python-tests runs this file
# with rhino3dm's geometry in place of RhinoCommon's.
import decayfab
import decayfab.grasshopper

toolpath = kinds = print_layer = points = quad_mesh = gcode = metrics = None
log = ""


def _given(name, default):
    value = globals().get(name)
    return default if value is None else value


if boundary is None:  # noqa: F821 - Grasshopper sets the inputs as globals
    log = "connect a closed boundary curve"
elif _given("run", True):
    try:
        out = decayfab.grasshopper.toolpath_component(
            boundary,  # noqa: F821
            holes=[h for h in (_given("holes", None) or []) if h is not None],
            density=_given("density", None),
            s_min_mm=float(_given("s_min", 1.5)),
            s_max_mm=float(_given("s_max", 6.0)),
            direction=_given("direction", None),
            layers=int(_given("layers", 2)),
        )
        toolpath, kinds, print_layer = out.toolpath, out.kinds, out.layers
        points, quad_mesh, gcode = out.points, out.quad_mesh, out.gcode
        metrics = ["{} = {}".format(k, v) for k, v in sorted(out.metrics.items())]
        log = "decayfab {}: {} polylines, {:.0f} mm of pattern".format(
            decayfab.version_string(), len(toolpath), out.metrics["pattern_length_mm"])
    except (decayfab.DecayfabError, ValueError, TypeError) as e:
        log = "decayfab: {}".format(e)
else:
    log = "set run to true to compute"
