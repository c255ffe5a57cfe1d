"""The logic of decayfab's Grasshopper components, in RhinoCommon's names: Curve, Polyline and
Mesh in, a component's outputs out (Polyline, Point3d, Mesh, text). Inside Rhino 8 the types are
RhinoCommon's; outside, rhino3dm's (the same classes), which is how the tests run it.

:func:`toolpath_component` is what the Rhino 8 script component
(bindings/python/rhino/decayfab_toolpath_component.py) calls:

    out = toolpath_component(boundary, holes=[hole], density="map.png", s_min_mm=1.5, s_max_mm=6)
    out.toolpath      # Polyline per segment, print order
    out.kinds         # "pattern" / "pass" / "travel", per polyline
    out.layers        # print layer (0 = bottom), per polyline
    out.points        # the dithered points, Point3d
    out.quad_mesh     # the quad-dominant Mesh
    out.gcode         # G-code text
    out.metrics       # dict of the pipeline's metrics
"""

import math
from collections import namedtuple

from . import rhino
from .field import Field
from .mapping import Map, Material
from .pipeline import run_pipeline
from .toolpath import Graph, toolpath, tour

#: The outputs of :func:`toolpath_component`, in the component's output order.
ToolpathOutputs = namedtuple("ToolpathOutputs", "toolpath kinds layers points quad_mesh gcode metrics")
#: The outputs of :func:`mesh_toolpath_component`.
MeshToolpathOutputs = namedtuple("MeshToolpathOutputs", "toolpath kinds layers gcode metrics")


def _density_map(density, bounds, argument="density"):
    """A :class:`Map` from what a component's density input may hold: None (ρ = 1), a number
    (constant ρ), the path of an image file or its bytes (stretched over the boundary's bounding
    box), a ``(image, (min_x, min_y, width_mm, height_mm))`` pair, a
    :class:`decayfab.rhino.PlacedImage`, a callable ``f(x, y) -> ρ``, or a Map."""
    min_x, min_y, max_x, max_y = bounds
    rect = (min_x, min_y, max_x - min_x, max_y - min_y)
    if density is None:
        return Map.constant(1.0)
    if isinstance(density, Map):
        return Map.combine([density], "max")  # a map of our own, so the caller's may be closed
    if isinstance(density, rhino.PlacedImage):
        return Map.image_bytes(density.data, density.rect)
    if isinstance(density, tuple) and len(density) == 2 and isinstance(density[1], (tuple, list)):
        image, rect = density
        return _image_map(image, tuple(rect), argument)
    if isinstance(density, (int, float)) and not isinstance(density, bool):
        if not (0 <= density <= 1):
            raise ValueError("{}: a constant density must be in [0, 1], got {!r}".format(argument, density))
        return Map.constant(float(density))
    if isinstance(density, (str, bytes, bytearray)) or hasattr(density, "__fspath__"):
        return _image_map(density, rect, argument)
    if callable(density):
        return Map.function(density)
    raise TypeError("{}: expected None, a number, an image path or bytes, (image, rect), a function or a Map, got {!r}".format(argument, type(density).__name__))


def _image_map(image, rect, argument):
    if isinstance(image, (bytes, bytearray)):
        return Map.image_bytes(image, rect)
    return Map.image_file(image, rect)


def _field(direction, argument="direction"):
    """A :class:`Field` from a component's direction input: None (0°), an angle in degrees, a
    Curve or Polyline the strands follow, or a Field."""
    if direction is None:
        return Field.constant(0.0)
    if isinstance(direction, Field):
        return direction.rotated(0.0)
    if isinstance(direction, (int, float)) and not isinstance(direction, bool):
        if not math.isfinite(direction):
            raise ValueError("{}: expected a finite angle in degrees, got {!r}".format(argument, direction))
        return Field.constant(float(direction))
    points = _open_curve_points(direction, argument)
    return Field.polyline(points, closed=False, blend_mm=5.0)


def _open_curve_points(curve, argument, tolerance_mm=0.05):
    exact = rhino._try_polyline(curve)
    if exact is not None:
        return [(p.X, p.Y) for p in exact]
    if hasattr(curve, "PointAt") and hasattr(curve, "Domain"):
        return [(p[0], p[1]) for p in rhino._sample(curve, tolerance_mm, 1000000)]
    raise TypeError("{}: expected an angle, a Curve or a Polyline, got {!r}".format(argument, type(curve).__name__))


def _polyline_outputs(path, rg):
    lines, kinds, layers = [], [], []
    for line, segment in rhino.toolpath_polylines(path, rg):
        lines.append(line)
        kinds.append(segment.kind)
        layers.append(segment.layer)
    return lines, kinds, layers


def toolpath_component(boundary, holes=None, density=None, s_min_mm=1.5, s_max_mm=6.0, direction=None, layers=2,
                       layer_height_mm=1.0, seed=0, tolerance_mm=0.05, progress=None, **pipeline_options):
    """Closed boundary Curve (and hole Curves) + a density → the toolpath as Polylines, the
    points, the quad Mesh, G-code and metrics (:class:`ToolpathOutputs`).

    ``density``: see ``_density_map`` (an image path, a number, a function...); white = dense
    = bead spacing ``s_min_mm``, black = ``s_max_mm``. ``direction``: None (strands along x and
    y), an angle in degrees, or a guide Curve/Polyline. Further keywords are fields of
    decayfab_pipeline_options."""
    rg = rhino.geometry()
    with rhino.shape_from_curves(boundary, holes or (), tolerance_mm) as shape, \
            _density_map(density, shape.bounds) as rho, \
            Material(rho, s_min_mm, s_max_mm) as material, \
            _field(direction) as field, \
            run_pipeline(shape, material, field, None, progress, layers=int(layers), layer_height_mm=float(layer_height_mm),
                         dither_seed=int(seed), **pipeline_options) as result:
        lines, kinds, layer_of = _polyline_outputs(result, rg)
        with result.stage("points") as points:
            point_out = rhino.point_list(points.xy(numpy=False), 0.0, rg)
        with result.stage("quad_mesh") as quads:
            mesh = rhino.mesh_of(quads, rg)
        return ToolpathOutputs(lines, kinds, layer_of, point_out, mesh, result.gcode_text(), result.metrics)


def _mesh_in(mesh, argument="mesh"):
    """A :class:`decayfab.Mesh` of a Rhino Mesh (its XY; each face made counter-clockwise)."""
    from .mesh import Mesh

    n_vertices = rhino.count_of(mesh.Vertices)
    vertices = []
    for i in range(n_vertices):
        p = mesh.Vertices.Point3dAt(i) if hasattr(mesh.Vertices, "Point3dAt") else mesh.Vertices[i]
        vertices.append((p.X, p.Y))
    faces = []
    for i in range(rhino.count_of(mesh.Faces)):
        face = rhino.face_indices(mesh.Faces[i])
        if _face_area(vertices, face) < 0:
            face.reverse()
        faces.append(face)
    if not faces:
        raise ValueError("{}: the mesh has no faces".format(argument))
    return Mesh(vertices, faces)


def _face_area(vertices, face):
    return 0.5 * sum(vertices[face[k - 1]][0] * vertices[face[k]][1] - vertices[face[k]][0] * vertices[face[k - 1]][1] for k in range(len(face)))


def mesh_toolpath_component(mesh, boundary, holes=None, layers=2, layer_height_mm=1.0, tolerance_mm=0.05, progress=None, **toolpath_options):
    """A quad (or mixed) Mesh of the designer's own + its boundary Curve → the toolpath along
    the mesh's medial graph: Polylines, kinds, layers, G-code, metrics
    (:class:`MeshToolpathOutputs`). Further keywords are fields of decayfab_toolpath_options."""
    rg = rhino.geometry()
    with rhino.shape_from_curves(boundary, holes or (), tolerance_mm) as shape, \
            _mesh_in(mesh) as m, Graph.medial(m) as graph, tour(graph, progress) as t, \
            toolpath(graph, t, shape, None, layers=int(layers), layer_height_mm=float(layer_height_mm), **toolpath_options) as path:
        lines, kinds, layer_of = _polyline_outputs(path, rg)
        metrics = dict(path.metrics)
        metrics.update({"tour_" + k: v for k, v in t.metrics.items()})
        return MeshToolpathOutputs(lines, kinds, layer_of, path.gcode_text(), metrics)
