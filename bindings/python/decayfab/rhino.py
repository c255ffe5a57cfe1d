"""Rhino geometry in and out of decayfab, with RhinoCommon's types inside Rhino 8 and
rhino3dm's (the same OpenNURBS classes, from PyPI: ``pip install decayfab[rhino]``) anywhere
else:

- closed curves (Curve, PolylineCurve, Polyline, NurbsCurve...) to a :class:`decayfab.Shape`
  (:func:`shape_from_curves`), sampled within a chord tolerance;
- a .3dm file to the shape (the largest closed curve and the closed curves inside it as holes)
  and an optional grey image placed in it (an object whose material has a bitmap texture, like
  Rhino's Picture; the image file embedded in the .3dm or beside it) (:func:`read_3dm`);
- a pipeline result to Rhino objects (:func:`toolpath_polylines`, :func:`mesh_of`,
  :func:`point_list`) and to a .3dm file: the toolpath as one polyline per segment on a layer
  per print layer and segment kind, the quad mesh as a Mesh, the dithered points as a point
  cloud and the outline (:func:`write_3dm`).

Millimetres; the curves must lie in a plane parallel to XY (z is dropped, and checked).
"""

import base64
import math
import os
from collections import namedtuple

from .shape import Shape

#: A grey image placed in a .3dm: its encoded bytes (PNG/JPEG/TIFF), the rectangle it covers
#: (min_x, min_y, width_mm, height_mm), and its file name as the .3dm records it.
PlacedImage = namedtuple("PlacedImage", "data rect file_name")
#: What :func:`read_3dm` found: the shape, its rings as point lists, and the image (or None).
Model = namedtuple("Model", "shape outer holes image")


def geometry():
    """The module of Rhino's geometry types: ``Rhino.Geometry`` inside Rhino, else rhino3dm."""
    try:
        import Rhino.Geometry as rg  # noqa: N813 - RhinoCommon inside Rhino 8

        return rg
    except ImportError:
        pass
    try:
        import rhino3dm
    except ImportError:
        raise ImportError("decayfab.rhino needs Rhino 8 or the rhino3dm package (pip install decayfab[rhino])") from None
    return rhino3dm


def _rhino3dm():
    try:
        import rhino3dm
    except ImportError:
        raise ImportError(".3dm files need the rhino3dm package (pip install decayfab[rhino])") from None
    return rhino3dm


# ---------------------------------------------------------------------------------------------
# Curves in


def _try_polyline(curve):
    """The curve's exact polyline points if it is one, else None (both libraries' spellings)."""
    if hasattr(curve, "PointCount") and hasattr(curve, "Point"):  # PolylineCurve
        return [curve.Point(i) for i in range(curve.PointCount)]
    if type(curve).__name__ in ("Polyline", "Point3dList"):
        return [curve[i] for i in range(curve.Count)]
    try:
        found = curve.TryGetPolyline()
    except (AttributeError, TypeError):
        return None
    if isinstance(found, tuple):  # RhinoCommon through pythonnet: (ok, polyline)
        found = found[1] if found[0] else None
    if found is None:
        return None
    return [found[i] for i in range(found.Count)]


def _sample(curve, tolerance_mm, max_points):
    """Points along a smooth curve whose chords stay within ``tolerance_mm`` of it."""
    t0, t1 = curve.Domain.T0, curve.Domain.T1
    spans = max(1, int(getattr(curve, "SpanCount", 1)))
    degree = max(1, int(getattr(curve, "Degree", 3)))
    n = max(16, spans * max(4, 2 * degree))
    params = [t0 + (t1 - t0) * i / n for i in range(n + 1)]

    def xy(t):
        p = curve.PointAt(t)
        return (p.X, p.Y, p.Z)

    out = [xy(params[0])]
    stack = [(params[i], params[i + 1], xy(params[i]), xy(params[i + 1]), 0) for i in range(n - 1, -1, -1)]
    while stack:
        a, b, pa, pb, depth = stack.pop()
        m = 0.5 * (a + b)
        pm = xy(m)
        deviation = _distance_to_segment(pm, pa, pb)
        if deviation > tolerance_mm and depth < 30:
            stack.append((m, b, pm, pb, depth + 1))
            stack.append((a, m, pa, pm, depth + 1))
            continue
        out.append(pb)
        if len(out) > max_points:
            raise ValueError("curve: more than {} points are needed for a chord tolerance of {} mm".format(max_points, tolerance_mm))
    return out


def _distance_to_segment(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    px, py = p[0] - a[0], p[1] - a[1]
    length2 = ax * ax + ay * ay
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, (px * ax + py * ay) / length2))
    return math.hypot(px - t * ax, py - t * ay)


def curve_points(curve, tolerance_mm=0.05, argument="curve", max_points=1000000):
    """The points of a closed planar curve (any RhinoCommon/rhino3dm curve, a Polyline, or a
    sequence of points with X, Y or (x, y)) as a list of (x, y), without the closing point.
    Polylines are taken exactly; other curves are sampled so that every chord is within
    ``tolerance_mm`` of the curve. Raises ValueError for an open curve or one that is not in a
    plane parallel to XY."""
    if tolerance_mm <= 0 or not math.isfinite(tolerance_mm):
        raise ValueError("tolerance_mm: expected a finite number > 0, got {!r}".format(tolerance_mm))
    if hasattr(curve, "IsClosed") and not callable(curve.IsClosed) and not curve.IsClosed:
        raise ValueError("{}: the curve is open; a shape needs closed curves".format(argument))
    exact = _try_polyline(curve) if not isinstance(curve, (list, tuple)) else list(curve)
    if exact is not None:
        pts = [(p.X, p.Y, p.Z) if hasattr(p, "X") else (float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else 0.0) for p in exact]
    elif hasattr(curve, "PointAt") and hasattr(curve, "Domain"):
        pts = _sample(curve, tolerance_mm, max_points)
    else:
        raise TypeError("{}: expected a Rhino curve, a Polyline or a sequence of points, got {!r}".format(argument, type(curve).__name__))
    if len(pts) >= 2 and math.hypot(pts[0][0] - pts[-1][0], pts[0][1] - pts[-1][1]) <= 1e-9 * (1 + abs(pts[0][0]) + abs(pts[0][1])):
        pts = pts[:-1]
    elif not isinstance(curve, (list, tuple)):  # a point list implies its closing segment
        raise ValueError("{}: the curve does not end where it starts; a shape needs closed curves".format(argument))
    if len(pts) < 3:
        raise ValueError("{}: a closed curve needs at least 3 distinct points, got {}".format(argument, len(pts)))
    zs = [p[2] for p in pts]
    if max(zs) - min(zs) > tolerance_mm:
        raise ValueError("{}: the curve is not in a plane parallel to XY (z from {} to {} mm)".format(argument, min(zs), max(zs)))
    return [(p[0], p[1]) for p in pts]


def _signed_area(ring):
    return 0.5 * sum(ring[i - 1][0] * ring[i][1] - ring[i][0] * ring[i - 1][1] for i in range(len(ring)))


def _inside(point, ring):
    x, y = point
    inside = False
    for i in range(len(ring)):
        (x1, y1), (x2, y2) = ring[i - 1], ring[i]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def shape_from_curves(outer, holes=(), tolerance_mm=0.05):
    """A :class:`decayfab.Shape` from an outer closed curve and hole curves (see
    :func:`curve_points`)."""
    outer_pts = curve_points(outer, tolerance_mm, "outer")
    hole_pts = [curve_points(h, tolerance_mm, "holes[{}]".format(i)) for i, h in enumerate(holes or ())]
    return Shape(outer_pts, hole_pts)


def split_outer_and_holes(rings):
    """The ring of largest area and the rings inside it; ValueError for a ring outside it or
    inside a hole (one shape has one outer ring and holes, no islands)."""
    if not rings:
        raise ValueError("curves: no closed curve found")
    order = sorted(range(len(rings)), key=lambda i: -abs(_signed_area(rings[i])))
    outer, holes = rings[order[0]], []
    for i in order[1:]:
        ring = rings[i]
        if not _inside(ring[0], outer):
            raise ValueError("curves[{}]: a closed curve lies outside the largest one; put each part's curves on a layer of its own".format(i))
        if any(_inside(ring[0], h) for h in holes):
            raise ValueError("curves[{}]: a closed curve lies inside a hole (islands are not supported)".format(i))
        holes.append(ring)
    return outer, holes


# ---------------------------------------------------------------------------------------------
# .3dm in


def _layer_matches(model, attributes, layer):
    if layer is None:
        return True
    index = attributes.LayerIndex
    if index < 0 or index >= len(model.Layers):
        return False
    entry = model.Layers[index]
    return layer in (entry.Name, entry.FullPath)


def _image_of(model, obj, folder):
    attributes = obj.Attributes
    if attributes.MaterialIndex < 0 or attributes.MaterialIndex >= len(model.Materials):
        return None
    texture = model.Materials[attributes.MaterialIndex].GetBitmapTexture()
    if texture is None or not texture.FileName:
        return None
    name = texture.FileName
    encoded = model.GetEmbeddedFileAsBase64(name)
    if encoded:
        data = base64.b64decode(encoded)
    else:
        candidates = [name, os.path.join(folder, name), os.path.join(folder, os.path.basename(name.replace("\\", "/")))]
        path = next((p for p in candidates if os.path.isfile(p)), None)
        if path is None:
            raise ValueError("image: the bitmap {!r} is neither embedded in the .3dm nor found beside it".format(name))
        with open(path, "rb") as f:
            data = f.read()
    box = obj.Geometry.GetBoundingBox()
    width, height = box.Max.X - box.Min.X, box.Max.Y - box.Min.Y
    if not (width > 0 and height > 0):
        raise ValueError("image: the picture object has no extent in XY ({} x {} mm)".format(width, height))
    return PlacedImage(data, (box.Min.X, box.Min.Y, width, height), name)


def read_3dm(path, layer=None, tolerance_mm=0.05):
    """Reads a .3dm file: the closed planar curves (on ``layer``, a name or full path, if given)
    become a :class:`Model` whose ``shape`` is the largest curve with the curves inside it as
    holes; ``image`` is the first object with a bitmap texture (a Picture), or None. Close
    ``model.shape`` when done."""
    r3 = _rhino3dm()
    model = r3.File3dm.Read(os.fspath(path))
    if model is None:
        raise ValueError("path: {} is not a readable .3dm file".format(path))
    folder = os.path.dirname(os.path.abspath(os.fspath(path)))
    rings, image = [], None
    for i, obj in enumerate(model.Objects):
        if not _layer_matches(model, obj.Attributes, layer):
            continue
        g = obj.Geometry
        if isinstance(g, r3.Curve):
            if g.IsClosed:
                rings.append(curve_points(g, tolerance_mm, "objects[{}]".format(i)))
        elif image is None:
            image = _image_of(model, obj, folder)
    outer, holes = split_outer_and_holes(rings)
    return Model(Shape(outer, holes), outer, holes, image)


# ---------------------------------------------------------------------------------------------
# Results out


def point3d(rg, p):
    return rg.Point3d(float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else 0.0)


def polyline(rg, points):
    line = rg.Polyline()
    for p in points:
        line.Add(float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else 0.0)
    return line


def toolpath_polylines(toolpath, rg=None):
    """One (Polyline, segment) pair per toolpath segment, in print order (``toolpath``: a
    :class:`decayfab.Toolpath` or a pipeline result)."""
    rg = geometry() if rg is None else rg
    return [(polyline(rg, s.points), s) for s in toolpath.segments(numpy=False)]


def count_of(collection):
    """The length of a RhinoCommon (``Count``) or rhino3dm (``len``) collection."""
    count = getattr(collection, "Count", None)
    return count if isinstance(count, int) else len(collection)


def face_indices(face):
    """A mesh face's vertex indices: [a, b, c] for a triangle, [a, b, c, d] for a quad (a
    RhinoCommon MeshFace, or rhino3dm's (a, b, c, d) tuple, whose triangles repeat c)."""
    a, b, c, d = tuple(face) if isinstance(face, (tuple, list)) else (face.A, face.B, face.C, face.D)
    return [a, b, c] if c == d else [a, b, c, d]


def mesh_of(mesh, rg=None):
    """A Rhino Mesh of a :class:`decayfab.Mesh` (z = 0; quads and triangles; faces of more
    than four vertices are fanned into triangles)."""
    rg = geometry() if rg is None else rg
    out = rg.Mesh()
    if hasattr(out.Vertices, "UseDoublePrecisionVertices"):
        out.Vertices.UseDoublePrecisionVertices = True  # mm coordinates exactly, not as floats
    # rhino3dm's Add stores floats; AddPoint3d keeps the doubles (RhinoCommon's Add does).
    add = getattr(out.Vertices, "AddPoint3d", None) or out.Vertices.Add
    for x, y, z in mesh.vertices_xyz(numpy=False):
        add(x, y, z)
    for face in mesh.faces:
        if len(face) == 3:
            out.Faces.AddFace(face[0], face[1], face[2])
        elif len(face) == 4:
            out.Faces.AddFace(face[0], face[1], face[2], face[3])
        else:
            for k in range(1, len(face) - 1):
                out.Faces.AddFace(face[0], face[k], face[k + 1])
    return out


def point_list(xy, z=0.0, rg=None):
    """Point3d of every (x, y) (at height ``z``)."""
    rg = geometry() if rg is None else rg
    return [rg.Point3d(float(p[0]), float(p[1]), float(z)) for p in xy]


#: Layer names of :func:`write_3dm`, under the parent layer "decayfab".
LAYER_OUTLINE, LAYER_POINTS, LAYER_QUADS = "outline", "points", "quad mesh"


def layer_name(print_layer, kind):
    """The .3dm layer of a segment: ``"layer 1 pattern"`` for the bottom layer's pattern."""
    return "layer {} {}".format(print_layer + 1, kind)


def write_3dm(path, result, shape=None, version=8):
    """Writes a pipeline result to a .3dm file (Rhino ``version``, 8 by default): under a parent
    layer "decayfab", every toolpath segment as a polyline on ``layer_name(layer, kind)`` (its
    user strings give ``decayfab.segment``, ``.layer`` and ``.kind``), the quad mesh as a Mesh
    on "quad mesh", the dithered points as a point cloud on "points" and the rings of ``shape``
    (default: none) on "outline". Returns {layer name: object count}."""
    r3 = _rhino3dm()
    model = r3.File3dm()
    model.Settings.ModelUnitSystem = r3.UnitSystem.Millimeters
    root = r3.Layer()
    root.Name = "decayfab"
    root_index = model.Layers.Add(root)
    root_id = model.Layers[root_index].Id
    layers, counts = {}, {}

    def layer_index(name, color):
        if name not in layers:
            entry = r3.Layer()
            entry.Name = name
            entry.ParentLayerId = root_id
            entry.Color = color
            layers[name] = model.Layers.Add(entry)
            counts[name] = 0
        counts[name] += 1
        return layers[name]

    def attributes(name, color, strings=()):
        a = r3.ObjectAttributes()
        a.LayerIndex = layer_index(name, color)
        for k, v in strings:
            a.SetUserString(k, str(v))
        return a

    colors = {"pattern": (30, 90, 200, 255), "pass": (200, 120, 20, 255), "travel": (150, 150, 150, 255)}
    for line, s in toolpath_polylines(result, r3):
        a = attributes(layer_name(s.layer, s.kind), colors[s.kind], [("decayfab.segment", s.index), ("decayfab.layer", s.layer), ("decayfab.kind", s.kind)])
        a.Name = "segment {}".format(s.index)
        model.Objects.AddPolyline(line, a)
    with result.stage("quad_mesh") as quads:
        model.Objects.AddMesh(mesh_of(quads, r3), attributes(LAYER_QUADS, (90, 160, 90, 255)))
    with result.stage("points") as points:
        cloud = r3.PointCloud()
        for p in point_list(points.xy(numpy=False), 0.0, r3):
            cloud.Add(p)
        model.Objects.AddPointCloud(cloud, attributes(LAYER_POINTS, (0, 0, 0, 255)))
    if shape is not None:
        for ring in shape.rings:
            model.Objects.AddPolyline(polyline(r3, ring + ring[:1]), attributes(LAYER_OUTLINE, (200, 30, 30, 255)))
    if not model.Write(os.fspath(path), version):
        raise OSError("cannot write the .3dm file {}".format(path))
    return counts
