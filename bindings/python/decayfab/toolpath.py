"""The pattern graph (decayfab_graph_*), its tour (decayfab_tour_*) and the printable toolpath
with its exports (decayfab_toolpath_*): the stages after the quad mesh.

    with decayfab.Graph.medial(quads) as graph, decayfab.tour(graph) as t, \\
         decayfab.toolpath(graph, t, shape, layers=3) as path:
        path.write_gcode("part.gcode")
        for segment in path.segments():
            print(segment.layer, segment.kind, len(segment.points))
"""

import ctypes
from collections import namedtuple
from ctypes import c_double, c_int32, c_size_t, c_uint32, c_void_p

from . import _native
from . import constants as C
from ._util import Handle, Points, ProgressCallback, borrowed, call_checked, copied, default_options, filled, handle_of, path_bytes, writable_doubles
from .errors import BufferTooSmallError
from .mesh import Mesh
from .shape import Shape

_lib = _native.lib

#: Segment kinds by their C value (DECAYFAB_SEGMENT_*).
SEGMENT_KINDS = {C.DECAYFAB_SEGMENT_PATTERN: "pattern", C.DECAYFAB_SEGMENT_PASS: "pass", C.DECAYFAB_SEGMENT_TRAVEL: "travel"}
#: The per-point arrays by name (DECAYFAB_POINT_ARRAY_*).
POINT_ARRAYS = {
    "extrude": C.DECAYFAB_POINT_ARRAY_EXTRUDE,
    "layer": C.DECAYFAB_POINT_ARRAY_LAYER,
    "segment": C.DECAYFAB_POINT_ARRAY_SEGMENT,
    "kind": C.DECAYFAB_POINT_ARRAY_KIND,
}

#: One toolpath segment: its index, layer (0 = bottom), kind ("pattern", "pass", "travel"),
#: whether it extrudes, the range [start, stop) of its points in the toolpath's point list,
#: and the points themselves ((x, y, z) rows, mm).
Segment = namedtuple("Segment", "index layer kind extrude start stop points")


def text_of(function, *arguments):
    """Runs a ``(…, char *buffer, size_t capacity, size_t *out_len)`` function twice (size, then
    text) and returns the text as str."""
    length = c_size_t(0)
    try:
        function(*arguments, None, 0, ctypes.byref(length))
    except BufferTooSmallError:
        pass
    buffer = ctypes.create_string_buffer(length.value + 1)
    function(*arguments, buffer, len(buffer), ctypes.byref(length))
    return buffer.raw[: length.value].decode("utf-8")


class Graph(Handle):
    """A plane pattern graph (decayfab_graph): :meth:`medial` or :meth:`dual` of a mesh, or
    ``Graph(positions, edges)`` from (x, y) positions and vertex-index pairs."""

    _free_name = "decayfab_graph_free"

    def __init__(self, positions, edges):
        pts = Points(positions, "positions")
        flat = (c_uint32 * max(1, 2 * len(edges)))()
        for i, (a, b) in enumerate(edges):
            if a < 0 or b < 0:
                raise ValueError("edges[{}]: vertex indices must be ≥ 0, got ({}, {})".format(i, a, b))
            flat[2 * i], flat[2 * i + 1] = int(a), int(b)
        out = c_void_p()
        call_checked((), _lib.decayfab_graph_new, pts.pointer, pts.count, flat if edges else None, len(edges), ctypes.byref(out))
        Handle.__init__(self, out.value)

    @classmethod
    def medial(cls, mesh):
        """The medial graph of ``mesh``: a vertex per mesh edge, a cycle per face (Eulerian)."""
        return cls._create(_lib.decayfab_graph_new_medial, handle_of(mesh, Mesh, "mesh"), keep=mesh._keep)

    @classmethod
    def dual(cls, mesh, duplicate_edges=True):
        """The Eulerian dual graph of ``mesh`` (for quad meshes)."""
        o = default_options(_native.DualOptions, _lib.decayfab_dual_options_default, {"duplicate_edges": 1 if duplicate_edges else 0}, "dual options")
        return cls._create(_lib.decayfab_graph_new_dual, handle_of(mesh, Mesh, "mesh"), ctypes.byref(o), keep=mesh._keep)

    def _count(self, function):
        n = c_size_t(0)
        function(self._handle(), ctypes.byref(n))
        return n.value

    @property
    def vertex_count(self):
        return self._count(_lib.decayfab_graph_vertex_count)

    @property
    def edge_count(self):
        return self._count(_lib.decayfab_graph_edge_count)

    def positions(self, numpy=None):
        return borrowed(_lib.decayfab_graph_positions, self._handle(), c_double, 2, numpy)

    def edges(self, numpy=None):
        return borrowed(_lib.decayfab_graph_edges, self._handle(), c_uint32, 2, numpy)

    @property
    def degree_histogram(self):
        return copied(_lib.decayfab_graph_degree_histogram, (self._handle(),), c_size_t, 1, False)

    def validate(self):
        """Checks the invariants; returns the Euler report (decayfab_graph_report) as a dict."""
        return filled(_lib.decayfab_graph_validate, self._handle(), _native.GraphReport)


class Tour(Handle):
    """A closed walk over every edge of a graph (decayfab_tour)."""

    _free_name = "decayfab_tour_free"

    @property
    def metrics(self):
        """decayfab_tour_metrics as a dict (jumps, turns in degrees, circuits...)."""
        return filled(_lib.decayfab_tour_metrics_get, self._handle(), _native.TourMetrics)

    def __len__(self):
        n = c_size_t(0)
        _lib.decayfab_tour_step_count(self._handle(), ctypes.byref(n))
        return n.value

    def vertices(self):
        """The vertex sequence of the walk."""
        return borrowed(_lib.decayfab_tour_vertices, self._handle(), c_uint32, 1, False)

    def steps(self):
        """(edge, forward) per step: ``forward`` is True when the edge is walked from its first
        vertex to its second."""
        edges = ctypes.POINTER(c_uint32)()
        forward = ctypes.POINTER(c_uint32)()
        n = c_size_t(0)
        _lib.decayfab_tour_steps(self._handle(), ctypes.byref(edges), ctypes.byref(forward), ctypes.byref(n))
        return [(edges[i], forward[i] == 1) for i in range(n.value)]

    def circuit_offsets(self):
        """Circuit c is steps ``offsets[c]`` to ``offsets[c + 1] − 1``."""
        return borrowed(_lib.decayfab_tour_circuit_offsets, self._handle(), c_uint32, 1, False)


def tour(graph, progress=None, **options):
    """A tour over every edge of ``graph``; keyword options are the fields of
    decayfab_tour_options (``algorithm=decayfab.constants.DECAYFAB_TOUR_...``)."""
    o = default_options(_native.TourOptions, _lib.decayfab_tour_options_default, options, "tour options")
    cb = ProgressCallback(progress)
    out = c_void_p()
    call_checked(graph._keep + (cb,), _lib.decayfab_tour_new, handle_of(graph, Graph, "graph"), ctypes.byref(o), cb.c_function, None, ctypes.byref(out))
    result = Tour.__new__(Tour)
    Handle.__init__(result, out.value, graph._keep)
    return result


def _svg_options(overrides):
    return default_options(_native.SvgOptions, _lib.decayfab_svg_options_default, overrides, "svg options")


def _gcode_options(overrides):
    return default_options(_native.GcodeOptions, _lib.decayfab_gcode_options_default, overrides, "gcode options")


class Toolpath(Handle):
    """The printable toolpath (decayfab_toolpath): layers of pattern, pass and travel segments
    in mm, their per-point arrays and metrics, and the exports (SVG, CSV, JSON, G-code)."""

    _free_name = "decayfab_toolpath_free"

    def __len__(self):
        n = c_size_t(0)
        _lib.decayfab_toolpath_point_count(self._handle(), ctypes.byref(n))
        return n.value

    def points(self, numpy=None):
        """Every point in print order: (n, 3) numpy array or a list of (x, y, z) tuples, mm."""
        return borrowed(_lib.decayfab_toolpath_points, self._handle(), c_double, 3, numpy)

    def copy_points_into(self, buffer):
        """Copies x, y, z of every point straight into the caller's writable buffer of doubles
        (a numpy array of shape (n, 3), ``array('d')``, a memoryview of a pinned .NET
        ``double[]``...), with no intermediate copy; returns the doubles written (3 · count).
        A buffer too small raises BufferTooSmallError and is left untouched."""
        pointer, capacity = writable_doubles(buffer, "buffer")
        n = c_size_t(0)
        _lib.decayfab_toolpath_copy_points(self._handle(), pointer, capacity, ctypes.byref(n))
        return n.value

    def copy_points_to_address(self, address, capacity):
        """Copies the points to ``capacity`` doubles at the raw ``address`` (an int: e.g. a
        pinned RhinoCommon ``Point3d[]``'s ``GCHandle.AddrOfPinnedObject()``, 24 bytes a point);
        returns the doubles written. The caller guarantees the memory."""
        if not isinstance(address, int) or address <= 0:
            raise ValueError("address: expected a non-zero int, got {!r}".format(address))
        if not isinstance(capacity, int) or capacity < 0:
            raise ValueError("capacity: expected a count of doubles ≥ 0, got {!r}".format(capacity))
        n = c_size_t(0)
        _lib.decayfab_toolpath_copy_points(self._handle(), ctypes.cast(address, ctypes.POINTER(c_double)), capacity, ctypes.byref(n))
        return n.value

    def point_array(self, name):
        """One per-point int array: "extrude" (1/0), "layer", "segment" or "kind" (a
        DECAYFAB_SEGMENT_* value)."""
        kind = POINT_ARRAYS.get(name) if isinstance(name, str) else name
        if kind not in POINT_ARRAYS.values():
            raise ValueError("name: expected one of {}, got {!r}".format(", ".join(POINT_ARRAYS), name))
        return borrowed(_lib.decayfab_toolpath_point_array, self._handle(), c_int32, 1, False, extra=(c_uint32(kind),))

    def segment_offsets(self):
        """Segment s is points ``offsets[s]`` to ``offsets[s + 1] − 1``."""
        segment = self.point_array("segment")
        offsets = [0]
        for i in range(1, len(segment)):
            if segment[i] != segment[i - 1]:
                offsets.append(i)
        if segment:
            offsets.append(len(segment))
        return offsets

    def segments(self, numpy=False):
        """Every segment in print order (:class:`Segment`)."""
        pts = self.points(numpy)
        layer, kind, extrude = self.point_array("layer"), self.point_array("kind"), self.point_array("extrude")
        offsets = self.segment_offsets()
        return [
            Segment(s, layer[a], SEGMENT_KINDS[kind[a]], extrude[a] == 1, a, b, pts[a:b]) for s, (a, b) in enumerate(zip(offsets, offsets[1:]))
        ]

    @property
    def metrics(self):
        return filled(_lib.decayfab_toolpath_metrics_get, self._handle(), _native.ToolpathMetrics)

    def layer_metrics(self, layer):
        return filled(_lib.decayfab_toolpath_layer_metrics_get, self._handle(), _native.LayerMetrics, c_size_t(layer))

    @property
    def options(self):
        """The options the toolpath was built with (decayfab_toolpath_options) as a dict."""
        return filled(_lib.decayfab_toolpath_options_get, self._handle(), _native.ToolpathOptions)

    # Exports ---------------------------------------------------------------------------
    def svg_text(self, shape=None, **svg_options):
        """The SVG preview (over ``shape``'s outline if given); keyword options are the fields of
        decayfab_svg_options."""
        shape_h = None if shape is None else handle_of(shape, Shape, "shape")
        return text_of(_lib.decayfab_toolpath_svg_text, self._handle(), shape_h, ctypes.byref(_svg_options(svg_options)))

    def write_svg(self, path, shape=None, **svg_options):
        shape_h = None if shape is None else handle_of(shape, Shape, "shape")
        _lib.decayfab_toolpath_write_svg(self._handle(), shape_h, ctypes.byref(_svg_options(svg_options)), path_bytes(path))

    def csv_text(self):
        """One row per point: layer,segment,kind,x_mm,y_mm,z_mm,extrude,cumulative_mm."""
        return text_of(_lib.decayfab_toolpath_csv_text, self._handle())

    def write_csv(self, path):
        _lib.decayfab_toolpath_write_csv(self._handle(), path_bytes(path))

    def json_text(self, tour=None):
        """The JSON report (with ``tour``'s metrics if given)."""
        tour_h = None if tour is None else handle_of(tour, Tour, "tour")
        return text_of(_lib.decayfab_toolpath_json_text, self._handle(), tour_h)

    def write_json(self, path, tour=None):
        tour_h = None if tour is None else handle_of(tour, Tour, "tour")
        _lib.decayfab_toolpath_write_json(self._handle(), tour_h, path_bytes(path))

    def gcode_text(self, **gcode_options):
        """G-code; keyword options are the fields of decayfab_gcode_options (extrude_on=...)."""
        return text_of(_lib.decayfab_toolpath_gcode_text, self._handle(), ctypes.byref(_gcode_options(gcode_options)))

    def write_gcode(self, path, **gcode_options):
        _lib.decayfab_toolpath_write_gcode(self._handle(), ctypes.byref(_gcode_options(gcode_options)), path_bytes(path))


def toolpath(graph, tour, shape, progress=None, **options):
    """The printable toolpath of ``tour`` over ``graph``, with the extra pass and start corner
    from ``shape``; keyword options are the fields of decayfab_toolpath_options."""
    o = default_options(_native.ToolpathOptions, _lib.decayfab_toolpath_options_default, options, "toolpath options")
    cb = ProgressCallback(progress)
    out = c_void_p()
    keep = graph._keep + tour._keep
    call_checked(
        keep + (cb,), _lib.decayfab_toolpath_new, handle_of(graph, Graph, "graph"), handle_of(tour, Tour, "tour"), handle_of(shape, Shape, "shape"), ctypes.byref(o), cb.c_function, None, ctypes.byref(out)
    )
    result = Toolpath.__new__(Toolpath)
    Handle.__init__(result, out.value, keep)
    return result


__all__ = ["Graph", "Segment", "Tour", "Toolpath", "toolpath", "tour"]
