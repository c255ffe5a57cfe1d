"""Point sets and meshes, and the stages between them: dithering (decayfab_dither), the
constrained Delaunay triangulation (decayfab_triangulate, decayfab_delaunay), alignment to a
field (decayfab_align) and quadrangulation (decayfab_quadrangulate).

    with decayfab.dither(shape, material, seed=1) as points, \\
         decayfab.triangulate(shape, points) as triangles, \\
         decayfab.align(triangles, shape, field.rotated(45)) as aligned, \\
         decayfab.quadrangulate(aligned, field.rotated(45)) as quads:
        vertices, faces = quads.vertices_xyz(), quads.faces
"""

import ctypes
from array import array
from ctypes import c_double, c_int32, c_size_t, c_uint32, c_uint64, c_void_p

from . import _native
from . import constants as C
from ._util import (
    DoublesOut,
    Handle,
    Points as _PointsIn,
    ProgressCallback,
    borrowed,
    call_checked,
    copied,
    default_options,
    handle_of,
    path_bytes,
    struct_at,
    writable_doubles,
)
from .field import Field, _singularities
from .mapping import Material
from .shape import Shape

_lib = _native.lib


def _run(cls, keep, progress, function, *arguments):
    """Calls ``function(*arguments, progress_fn, NULL, &out)`` and wraps ``out`` in ``cls``."""
    cb = ProgressCallback(progress)
    out = c_void_p()
    call_checked(tuple(keep) + (cb,), function, *arguments, cb.c_function, None, ctypes.byref(out))
    result = cls.__new__(cls)
    Handle.__init__(result, out.value, keep)
    return result


class PointSet(Handle):
    """A point set (decayfab_points): dithered by :func:`dither`, or the host's own points
    (``PointSet(xy)``, a sequence of (x, y) or an (n, 2) array, mm)."""

    _free_name = "decayfab_points_free"

    def __init__(self, points):
        pts = _PointsIn(points)
        out = c_void_p()
        call_checked((), _lib.decayfab_points_new, pts.pointer, pts.count, ctypes.byref(out))
        Handle.__init__(self, out.value)

    def __len__(self):
        n = c_size_t(0)
        _lib.decayfab_points_count(self._handle(), ctypes.byref(n))
        return n.value

    def xy(self, numpy=None):
        """The points: (n, 2) numpy array, or a list of (x, y) tuples (mm)."""
        return borrowed(_lib.decayfab_points_xy, self._handle(), c_double, 2, numpy)

    def copy_xy_into(self, buffer):
        """Copies the points (x, y interleaved) into the caller's writable buffer of doubles
        (numpy array, ``array('d')``...) without an intermediate copy; returns the number of
        doubles written (2 · count). A buffer too small raises BufferTooSmallError."""
        pointer, capacity = writable_doubles(buffer, "buffer")
        n = c_size_t(0)
        _lib.decayfab_points_copy_xy(self._handle(), pointer, capacity, ctypes.byref(n))
        return n.value

    @property
    def dither_report(self):
        """The report of the dithering that made the points (decayfab_dither_report) as a dict."""
        return struct_at(_lib.decayfab_points_dither_report, self._handle(), _native.DitherReport)

    def target_spacing(self, points):
        """The spacing the dithering sampled for, d(x) = 1/√n(x) mm, at each point."""
        pts = _PointsIn(points)
        out = DoublesOut(pts.count, pts.numpy)
        call_checked(self._keep, _lib.decayfab_points_target_spacing, self._handle(), pts.pointer, pts.count, out.pointer)
        return out.value()

    def write_svg(self, path, shape, radius_mm=0.5):
        """An SVG preview of the points (dots of ``radius_mm``) over ``shape``."""
        _lib.decayfab_points_write_svg(self._handle(), handle_of(shape, Shape, "shape"), float(radius_mm), path_bytes(path))


def dither(shape, material, progress=None, **options):
    """Points inside ``shape`` whose density follows ``material``; keyword options are the
    fields of decayfab_dither_options (``method=decayfab.constants.DECAYFAB_DITHER_LLOYD``,
    ``seed=3``, ``point_count=...``). Same inputs and seed give the same points."""
    o = default_options(_native.DitherOptions, _lib.decayfab_dither_options_default, options, "dither options")
    keep = material._keep
    return _run(PointSet, keep, progress, _lib.decayfab_dither, handle_of(shape, Shape, "shape"), handle_of(material, Material, "material"), ctypes.byref(o))


class Mesh(Handle):
    """A planar polygon mesh (decayfab_mesh): triangles, quads or mixed faces, counter-clockwise.

    ``Mesh(vertices, faces)``: ``vertices`` a sequence of (x, y[, z]) (z ignored) or an array,
    ``faces`` a sequence of vertex-index sequences of any degree ≥ 3. :meth:`from_faces4` takes
    RhinoCommon's four indices per face. Stage outputs (:func:`triangulate`, :func:`align`,
    :func:`quadrangulate`, results of the pipeline) also carry their stage's report."""

    _free_name = "decayfab_mesh_free"

    def __init__(self, vertices, faces):
        pts = _PointsIn(vertices, "vertices")
        offsets = array("i", [0])
        indices = array("i")
        for f, face in enumerate(faces):
            face = [int(v) for v in face]
            indices.extend(face)
            offsets.append(len(indices))
        o_ptr = (c_int32 * len(offsets)).from_buffer(offsets)
        i_ptr = (c_int32 * len(indices)).from_buffer(indices) if len(indices) else None
        out = c_void_p()
        call_checked((), _lib.decayfab_mesh_new, pts.pointer, pts.count, o_ptr, len(offsets) - 1, i_ptr, len(indices), ctypes.byref(out))
        Handle.__init__(self, out.value)

    @classmethod
    def from_faces4(cls, vertices, faces4):
        """Vertices and faces of four indices each (a triangle repeats its third index), the
        layout of RhinoCommon's MeshFace."""
        pts = _PointsIn(vertices, "vertices")
        flat = array("i")
        for i, face in enumerate(faces4):
            face = [int(v) for v in face]
            if len(face) != 4:
                raise ValueError("faces4[{}]: expected 4 indices, got {}".format(i, len(face)))
            flat.extend(face)
        f_ptr = (c_int32 * len(flat)).from_buffer(flat) if len(flat) else None
        return cls._create(_lib.decayfab_mesh_new_faces4, pts.pointer, pts.count, f_ptr, len(flat) // 4)

    @classmethod
    def read_obj(cls, path):
        return cls._create(_lib.decayfab_mesh_read_obj, path_bytes(path))

    @classmethod
    def read_off(cls, path):
        return cls._create(_lib.decayfab_mesh_read_off, path_bytes(path))

    def _count(self, function):
        n = c_size_t(0)
        function(self._handle(), ctypes.byref(n))
        return n.value

    @property
    def vertex_count(self):
        return self._count(_lib.decayfab_mesh_vertex_count)

    @property
    def face_count(self):
        return self._count(_lib.decayfab_mesh_face_count)

    @property
    def edge_count(self):
        return self._count(_lib.decayfab_mesh_edge_count)

    @property
    def boundary_loop_count(self):
        return self._count(_lib.decayfab_mesh_boundary_loop_count)

    def vertices_xy(self, numpy=None):
        return borrowed(_lib.decayfab_mesh_vertices_xy, self._handle(), c_double, 2, numpy)

    def vertices_xyz(self, numpy=None):
        """The vertices as (x, y, 0) rows (RhinoCommon Point3d layout)."""
        return borrowed(_lib.decayfab_mesh_vertices_xyz, self._handle(), c_double, 3, numpy)

    def copy_vertices_xyz_into(self, buffer):
        """Copies x, y, z of every vertex into the caller's writable buffer of doubles without
        an intermediate copy; returns the number of doubles written."""
        pointer, capacity = writable_doubles(buffer, "buffer")
        n = c_size_t(0)
        _lib.decayfab_mesh_copy_vertices_xyz(self._handle(), pointer, capacity, ctypes.byref(n))
        return n.value

    @property
    def faces(self):
        """Every face as a tuple of vertex indices (counter-clockwise, any degree)."""
        offsets = borrowed(_lib.decayfab_mesh_face_offsets, self._handle(), c_int32, 1, False)
        indices = borrowed(_lib.decayfab_mesh_face_indices, self._handle(), c_int32, 1, False)
        return [tuple(indices[offsets[f] : offsets[f + 1]]) for f in range(len(offsets) - 1)]

    def faces4(self, numpy=None):
        """Four indices per face (a triangle repeats its third), RhinoCommon's MeshFace layout;
        fails for faces of more than four vertices."""
        return borrowed(_lib.decayfab_mesh_faces4, self._handle(), c_int32, 4, numpy)

    def edges(self, numpy=None):
        """Every edge as a vertex pair (edge numbers as in the quadrangulation report)."""
        return copied(_lib.decayfab_mesh_copy_edges, (self._handle(),), c_int32, 2, numpy)

    @property
    def face_degree_histogram(self):
        """``histogram[d]`` = the number of faces with d vertices."""
        return copied(_lib.decayfab_mesh_face_degree_histogram, (self._handle(),), c_size_t, 1, False)

    def validate(self):
        """Checks every invariant; returns the report (decayfab_mesh_report) as a dict."""
        return struct_at(_lib.decayfab_mesh_validate, self._handle(), _native.MeshReport)

    def write_obj(self, path):
        _lib.decayfab_mesh_write_obj(self._handle(), path_bytes(path))

    def write_off(self, path):
        _lib.decayfab_mesh_write_off(self._handle(), path_bytes(path))

    def write_svg(self, path, shape, stroke_width_mm=0.2):
        """An SVG preview of the mesh over ``shape`` (faces tinted by degree)."""
        _lib.decayfab_mesh_write_svg(self._handle(), handle_of(shape, Shape, "shape"), float(stroke_width_mm), path_bytes(path))

    # Stage reports ----------------------------------------------------------------------
    @property
    def triangulation_report(self):
        return struct_at(_lib.decayfab_mesh_triangulation_report, self._handle(), _native.TriangulationReport)

    def sample_vertices(self):
        """For each point given to the triangulation, its vertex here (−1: dropped)."""
        return borrowed(_lib.decayfab_mesh_sample_vertices, self._handle(), c_int32, 1, False)

    @property
    def align_report(self):
        value = struct_at(_lib.decayfab_mesh_align_report, self._handle(), _native.AlignReport)
        for k in ("before", "after"):
            value[k] = {f: getattr(value[k], f) for f, _t in _native.EdgeStats._fields_}
        return value

    def align_histogram(self, after=True):
        """The deviation histogram (edges per bin of 45°/bins) after (or before) the alignment."""
        which = C.DECAYFAB_ALIGN_AFTER if after else C.DECAYFAB_ALIGN_BEFORE
        return borrowed(_lib.decayfab_mesh_align_histogram, self._handle(), c_uint64, 1, False, extra=(c_uint32(which),))

    def align_singularities(self):
        return _singularities(_lib.decayfab_mesh_align_singularities, self._handle())

    @property
    def quad_report(self):
        return struct_at(_lib.decayfab_mesh_quad_report, self._handle(), _native.QuadReport)

    def quad_removed_edges(self):
        """The input mesh's edges that the quadrangulation removed (one diagonal per quad)."""
        return borrowed(_lib.decayfab_mesh_quad_removed_edges, self._handle(), c_int32, 1, False)


def triangulate(shape, points, material=None, progress=None, **options):
    """The constrained Delaunay triangulation of ``points`` (a :class:`PointSet`) and the
    boundary of ``shape`` resampled at the target spacing (from the dithering, or from
    ``material`` with ``spacing=DECAYFAB_SPACING_MATERIAL``); keyword options are the fields of
    decayfab_triangulation_options."""
    o = default_options(_native.TriangulationOptions, _lib.decayfab_triangulation_options_default, options, "triangulation options")
    material_h = None if material is None else handle_of(material, Material, "material")
    keep = points._keep + (() if material is None else material._keep)
    return _run(Mesh, keep, progress, _lib.decayfab_triangulate, handle_of(shape, Shape, "shape"), handle_of(points, PointSet, "points"), material_h, ctypes.byref(o))


def delaunay(points, progress=None):
    """The plain Delaunay triangulation of bare ``points`` over their convex hull."""
    pts = _PointsIn(points)
    return _run(Mesh, (), progress, _lib.decayfab_delaunay, pts.pointer, pts.count)


def align(mesh, shape, field, material=None, progress=None, **options):
    """``mesh`` (triangles) with its vertices moved and edges flipped to run along ``field``;
    keyword options are the fields of decayfab_align_options."""
    o = default_options(_native.AlignOptions, _lib.decayfab_align_options_default, options, "align options")
    material_h = None if material is None else handle_of(material, Material, "material")
    keep = mesh._keep + field._keep + (() if material is None else material._keep)
    return _run(
        Mesh, keep, progress, _lib.decayfab_align, handle_of(mesh, Mesh, "mesh"), handle_of(shape, Shape, "shape"), handle_of(field, Field, "field"), material_h, ctypes.byref(o)
    )


def quadrangulate(mesh, field, progress=None, **options):
    """The triangles of ``mesh`` paired into convex quads across ``field``; keyword options are
    the fields of decayfab_quad_options."""
    o = default_options(_native.QuadOptions, _lib.decayfab_quad_options_default, options, "quad options")
    keep = mesh._keep + field._keep
    return _run(Mesh, keep, progress, _lib.decayfab_quadrangulate, handle_of(mesh, Mesh, "mesh"), handle_of(field, Field, "field"), ctypes.byref(o))


__all__ = ["Mesh", "PointSet", "align", "delaunay", "dither", "quadrangulate", "triangulate"]
