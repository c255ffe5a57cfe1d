"""The whole pipeline (decayfab_pipeline_run) and the paper's embedded samples
(decayfab_sample_*), with the toolpath exports.

    import decayfab
    with decayfab.Sample.point() as sample, sample.run() as result:
        print(result.metrics["pattern_length_mm"], result.tour["jumps"])
        result.write_gcode("part.gcode")
"""

import ctypes
from ctypes import byref, c_char_p, c_double, c_size_t, c_uint32, c_void_p

from . import _native
from ._util import Handle, ProgressCallback, call_checked, default_options, handle_of, numpy_module, path_bytes, set_fields, struct_dict
from .errors import BufferTooSmallError
from .field import Field
from .mapping import Map, Material
from .mesh import Mesh, PointSet
from .shape import Shape
from .toolpath import Graph, Tour, Toolpath

_lib = _native.lib

#: Names of the ``decayfab_pipeline_options`` fields run_pipeline takes as keywords.
OPTION_FIELDS = tuple(f for f, _t in _native.PipelineOptions._fields_ if f != "struct_size")


def _filled(cls, getter, handle):
    value = cls()
    value.struct_size = ctypes.sizeof(cls)
    getter(handle, byref(value))
    return value


def _text(function, *arguments):
    """Runs a ``(…, char *buffer, size_t capacity, size_t *out_len)`` function twice (size, then
    text) and returns the text as str."""
    length = c_size_t(0)
    try:
        function(*arguments, None, 0, byref(length))
    except BufferTooSmallError:
        pass
    buffer = ctypes.create_string_buffer(length.value + 1)
    function(*arguments, buffer, len(buffer), byref(length))
    return buffer.raw[: length.value].decode("utf-8")


def pipeline_options(options=None, **overrides):
    """A ``decayfab_pipeline_options`` from the defaults, a dict or a PipelineOptions struct,
    with keyword overrides (field names of the C struct)."""
    if isinstance(options, _native.PipelineOptions):
        value = _native.PipelineOptions.from_buffer_copy(options)
    else:
        value = _native.PipelineOptions()
        _lib.decayfab_pipeline_options_default(byref(value))
        if options is not None:
            set_fields(value, dict(options), "options")
    return set_fields(value, overrides, "options")


def _svg_options(**overrides):
    return default_options(_native.SvgOptions, _lib.decayfab_svg_options_default, overrides, "svg options")


def _gcode_options(**overrides):
    return default_options(_native.GcodeOptions, _lib.decayfab_gcode_options_default, overrides, "gcode options")


_STAGES = {
    "points": ("decayfab_pipeline_result_points", PointSet),
    "triangle_mesh": ("decayfab_pipeline_result_triangle_mesh", Mesh),
    "aligned_mesh": ("decayfab_pipeline_result_aligned_mesh", Mesh),
    "quad_mesh": ("decayfab_pipeline_result_quad_mesh", Mesh),
    "graph": ("decayfab_pipeline_result_graph", Graph),
    "tour": ("decayfab_pipeline_result_tour", Tour),
    "toolpath": ("decayfab_pipeline_result_toolpath", Toolpath),
}


class PipelineResult(Handle):
    """What decayfab_pipeline_run made: metrics, the toolpath (points and exports), the tour's
    metrics and the quad mesh. Close it (or use ``with``) to release the C result."""

    _free_name = "decayfab_pipeline_result_free"

    def _init(self, shape):
        self._shape = shape
        self._toolpath = Toolpath._create(_lib.decayfab_pipeline_result_toolpath, self._handle(), keep=self._keep)
        self._tour = Tour._create(_lib.decayfab_pipeline_result_tour, self._handle(), keep=self._keep)

    def close(self):
        for h in (getattr(self, "_toolpath", None), getattr(self, "_tour", None)):
            if h is not None:
                h.close()
        Handle.close(self)

    # Metrics -----------------------------------------------------------------------------
    @property
    def metrics_struct(self):
        """The run's ``decayfab_pipeline_metrics`` struct."""
        return _filled(_native.PipelineMetrics, _lib.decayfab_pipeline_result_metrics, self._handle())

    @property
    def metrics(self):
        """The run's metrics as a dict (the fields of decayfab_pipeline_metrics)."""
        return struct_dict(self.metrics_struct)

    @property
    def tour_metrics_struct(self):
        return _filled(_native.TourMetrics, _lib.decayfab_tour_metrics_get, self._tour._handle())

    @property
    def tour(self):
        """The tour's metrics as a dict (the fields of decayfab_tour_metrics: jumps, turns...)."""
        return struct_dict(self.tour_metrics_struct)

    @property
    def toolpath_metrics_struct(self):
        return _filled(_native.ToolpathMetrics, _lib.decayfab_toolpath_metrics_get, self._toolpath._handle())

    @property
    def toolpath_metrics(self):
        """The toolpath's metrics as a dict (the fields of decayfab_toolpath_metrics)."""
        return struct_dict(self.toolpath_metrics_struct)

    # Toolpath ----------------------------------------------------------------------------
    def toolpath_points(self, numpy=None):
        """The toolpath points in print order: a numpy array (n, 3) when ``numpy`` (default:
        when numpy is installed), else a list of (x, y, z) tuples, mm."""
        pointer = ctypes.POINTER(c_double)()
        count = c_size_t(0)
        _lib.decayfab_toolpath_points(self._toolpath._handle(), byref(pointer), byref(count))
        n = count.value
        np = numpy_module() if numpy is not False else None
        if numpy and np is None:
            raise RuntimeError("numpy is not installed")
        if n == 0:
            return np.empty((0, 3)) if np is not None else []
        flat = ctypes.cast(pointer, ctypes.POINTER(c_double * (3 * n))).contents
        if np is not None:
            return np.array(flat, dtype=np.float64).reshape(n, 3)
        values = list(flat)
        return [tuple(values[i : i + 3]) for i in range(0, 3 * n, 3)]

    @property
    def toolpath(self):
        """The toolpath points: a numpy array (n, 3) when numpy is installed, else a list of
        (x, y, z) tuples (see :meth:`toolpath_points`)."""
        return self.toolpath_points()

    def point_array(self, kind):
        """One per-point int array, ``kind`` a DECAYFAB_POINT_ARRAY_* value (extrude, layer, ...)."""
        length = c_size_t(0)
        tp = self._toolpath._handle()
        try:
            _lib.decayfab_toolpath_copy_point_array(tp, c_uint32(kind), None, 0, byref(length))
        except BufferTooSmallError:
            pass
        values = (ctypes.c_int32 * max(length.value, 1))()
        _lib.decayfab_toolpath_copy_point_array(tp, c_uint32(kind), values, length.value, byref(length))
        return list(values[: length.value])

    def segments(self, numpy=False):
        """Every toolpath segment in print order (see :meth:`Toolpath.segments`)."""
        return self._toolpath.segments(numpy)

    def copy_points_into(self, buffer):
        """Copies the toolpath points into the caller's buffer (see :meth:`Toolpath.copy_points_into`)."""
        return self._toolpath.copy_points_into(buffer)

    # Stages ------------------------------------------------------------------------------
    def stage(self, name):
        """A new object holding a copy of one stage's output: "points" (:class:`PointSet`),
        "triangle_mesh", "aligned_mesh", "quad_mesh" (:class:`Mesh`), "graph" (:class:`Graph`),
        "tour" (:class:`Tour`) or "toolpath" (:class:`Toolpath`). Close it when done."""
        try:
            function, cls = _STAGES[name]
        except KeyError:
            raise ValueError("name: expected one of {}, got {!r}".format(", ".join(_STAGES), name)) from None
        return cls._create(getattr(_lib, function), self._handle(), keep=self._keep)

    @property
    def quad_mesh(self):
        """The quad-dominant mesh as (vertices, faces): vertices a list of (x, y, z) tuples,
        faces a list of vertex-index tuples (counter-clockwise; 3 or 4 entries)."""
        with self.stage("quad_mesh") as mesh:
            return mesh.vertices_xyz(numpy=False), mesh.faces

    # Exports -------------------------------------------------------------------------------
    def _shape_handle(self, shape):
        shape = self._shape if shape is None else shape
        return None if shape is None else handle_of(shape, Shape, "shape")

    def svg_text(self, shape=None, **svg_options):
        """The SVG preview (over the outline of ``shape``, default the run's shape); keyword
        options are the fields of decayfab_svg_options."""
        o = _svg_options(**svg_options)
        return _text(_lib.decayfab_toolpath_svg_text, self._toolpath._handle(), self._shape_handle(shape), byref(o))

    def write_svg(self, path, shape=None, **svg_options):
        o = _svg_options(**svg_options)
        _lib.decayfab_toolpath_write_svg(self._toolpath._handle(), self._shape_handle(shape), byref(o), path_bytes(path))

    def csv_text(self):
        """The toolpath as CSV: layer,segment,kind,x_mm,y_mm,z_mm,extrude,cumulative_mm."""
        return _text(_lib.decayfab_toolpath_csv_text, self._toolpath._handle())

    def write_csv(self, path):
        _lib.decayfab_toolpath_write_csv(self._toolpath._handle(), path_bytes(path))

    def json_text(self):
        """The toolpath's JSON report (with the tour's metrics)."""
        return _text(_lib.decayfab_toolpath_json_text, self._toolpath._handle(), self._tour._handle())

    def write_json(self, path):
        _lib.decayfab_toolpath_write_json(self._toolpath._handle(), self._tour._handle(), path_bytes(path))

    def gcode_text(self, **gcode_options):
        """G-code; keyword options are the fields of decayfab_gcode_options (extrude_on=...)."""
        o = _gcode_options(**gcode_options)
        return _text(_lib.decayfab_toolpath_gcode_text, self._toolpath._handle(), byref(o))

    def write_gcode(self, path, **gcode_options):
        o = _gcode_options(**gcode_options)
        _lib.decayfab_toolpath_write_gcode(self._toolpath._handle(), byref(o), path_bytes(path))

    def report_json_text(self):
        """The run's JSON report (toolpath document plus the "pipeline" object)."""
        return _text(_lib.decayfab_pipeline_result_report_json, self._handle())

    def write_report_json(self, path):
        _lib.decayfab_pipeline_result_write_report_json(self._handle(), path_bytes(path))


def run_pipeline(shape, material, field=None, options=None, progress=None, **option_fields):
    """Runs every stage on ``shape`` with ``material`` along ``field`` (None: constant 0°).

    ``options``: None (the defaults), a dict or a PipelineOptions struct; keyword arguments set
    fields of decayfab_pipeline_options (``layers=3, layer_height_mm=0.8, ...``).
    ``progress``: ``callable(fraction)``; returning False cancels (CancelledError), an exception
    raised inside it cancels the run and is re-raised here."""
    o = pipeline_options(options, **option_fields)
    shape_h = handle_of(shape, Shape, "shape")
    material_h = handle_of(material, Material, "material")
    field_h = None if field is None else handle_of(field, Field, "field")
    cb = ProgressCallback(progress)
    out = c_void_p()
    call_checked((cb,), _lib.decayfab_pipeline_run, shape_h, material_h, field_h, byref(o), cb.c_function, None, byref(out))
    result = PipelineResult.__new__(PipelineResult)
    Handle.__init__(result, out.value, (shape,))
    try:
        result._init(shape)
    except BaseException:
        result.close()
        raise
    return result


class Sample:
    """One of the paper's embedded samples (decayfab_sample_*): its shape, density map,
    material, field, printed lengths and pipeline options. Close it (or use ``with``)."""

    POINT_SOURCE = 0
    LINE_SOURCE = 1
    GYROID = 2
    IMAGE = 3

    def __init__(self, sample_id):
        self.id = int(sample_id)
        sid = c_uint32(self.id)
        name = c_char_p()
        _lib.decayfab_sample_name(sid, byref(name))
        self.name = name.value.decode("utf-8")
        paper, pattern = c_double(), c_double()
        _lib.decayfab_sample_lengths(sid, byref(paper), byref(pattern))
        #: The printed length the paper reports (bounding-box pass included), mm.
        self.paper_length_mm = paper.value
        #: The pattern length alone (the pipeline's target), mm.
        self.pattern_length_mm = pattern.value
        self.shape = Shape._create(_lib.decayfab_sample_shape, sid)
        self.map = Map._create(_lib.decayfab_sample_map, sid)
        self.material = Material._create(_lib.decayfab_sample_material, sid)
        self.field = Field._create(_lib.decayfab_sample_field, sid)

    @classmethod
    def point(cls):
        return cls(cls.POINT_SOURCE)

    @classmethod
    def line(cls):
        return cls(cls.LINE_SOURCE)

    @classmethod
    def gyroid(cls):
        return cls(cls.GYROID)

    @classmethod
    def image(cls):
        return cls(cls.IMAGE)

    @property
    def options_struct(self):
        """The decayfab_pipeline_options the paper prints this sample with."""
        value = _native.PipelineOptions()
        _lib.decayfab_sample_pipeline_options(c_uint32(self.id), byref(value))
        return value

    @property
    def options(self):
        """The sample's pipeline options as a dict."""
        return struct_dict(self.options_struct)

    def run(self, progress=None, **option_fields):
        """Runs the pipeline as the paper prints the sample; keywords override options."""
        return run_pipeline(self.shape, self.material, self.field, self.options_struct, progress, **option_fields)

    def close(self):
        for h in (self.shape, self.map, self.material, self.field):
            h.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return "<decayfab.Sample {} ({})>".format(self.id, self.name)


