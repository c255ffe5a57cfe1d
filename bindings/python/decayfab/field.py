"""Direction fields: a cross (an angle defined modulo 90°) at every point of the plane, and
their smoothing into a per-vertex cross field on a mesh (decayfab_field_*)."""

import ctypes
from ctypes import c_double, c_float, c_int32, c_uint8, c_uint16, c_void_p

from . import _native
from ._util import DoublesOut, Handle, Points, ProgressCallback, borrowed, call_checked, default_options, doubles_in, handle_of, numpy_module, struct_at
from .mapping import Map

_lib = _native.lib


def _stress_callback(function):
    """A Python ``f(x, y) -> (sxx, syy, sxy)`` as a ``decayfab_stress_fn`` (an exception is kept,
    the sample reads NaN, and the call that evaluated the field re-raises it)."""

    class StressCallback:
        def __init__(self):
            self.error = None

            def trampoline(_user_data, x, y, out):
                if self.error is not None:
                    out[0] = out[1] = out[2] = float("nan")
                    return
                try:
                    sxx, syy, sxy = function(x, y)
                    out[0], out[1], out[2] = float(sxx), float(syy), float(sxy)
                except BaseException as e:  # noqa: B902 - nothing may cross into C
                    self.error = e
                    out[0] = out[1] = out[2] = float("nan")

            self.c_function = _native.STRESS_FN(trampoline)

        def take_error(self):
            error, self.error = self.error, None
            return error

    if not callable(function):
        raise TypeError("a stress function must be callable, got {!r}".format(function))
    return StressCallback()


class Field(Handle):
    """A direction field (opaque, immutable). Made with the class methods; fields built on a
    mesh (:meth:`mesh_angles`, :meth:`smoothed`) also give their per-vertex angles and
    singularities."""

    _free_name = "decayfab_field_free"

    @classmethod
    def constant(cls, angle_deg=0.0):
        """The same cross everywhere, ``angle_deg`` counter-clockwise from +x."""
        return cls._create(_lib.decayfab_field_new_constant, float(angle_deg))

    @classmethod
    def radial(cls, center):
        """Pointing away from ``center`` (x, y) mm."""
        return cls._create(_lib.decayfab_field_new_radial, float(center[0]), float(center[1]))

    @classmethod
    def tangential(cls, center):
        """Circling ``center`` (x, y) mm counter-clockwise."""
        return cls._create(_lib.decayfab_field_new_tangential, float(center[0]), float(center[1]))

    @classmethod
    def polyline(cls, points, closed=False, blend_mm=0.0):
        """Tangent to the polyline ``points`` (≥ 2 points, mm); ``blend_mm`` > 0 blends the
        segments' crosses (continuous field)."""
        pts = Points(points)
        return cls._create(_lib.decayfab_field_new_polyline, pts.pointer, pts.count, 1 if closed else 0, float(blend_mm))

    @classmethod
    def gradient(cls, map, step_mm=None, gradient_floor_per_mm=None):
        """Along the gradient of the density map ``map`` (steepest ascent)."""
        o = cls._gradient_options(step_mm, gradient_floor_per_mm)
        return cls._create(_lib.decayfab_field_new_gradient, handle_of(map, Map, "map"), ctypes.byref(o), keep=map._keep)

    @classmethod
    def isoline(cls, map, step_mm=None, gradient_floor_per_mm=None):
        """Along the isolines of the density map ``map``."""
        o = cls._gradient_options(step_mm, gradient_floor_per_mm)
        return cls._create(_lib.decayfab_field_new_isoline, handle_of(map, Map, "map"), ctypes.byref(o), keep=map._keep)

    @staticmethod
    def _gradient_options(step_mm, floor):
        overrides = {}
        if step_mm is not None:
            overrides["step_mm"] = step_mm
        if floor is not None:
            overrides["gradient_floor_per_mm"] = floor
        return default_options(_native.GradientOptions, _lib.decayfab_gradient_options_default, overrides, "gradient options")

    @classmethod
    def gray_pixels(cls, pixels, width, height, rect, sigma_mm, bits=8):
        """The dominant isoline direction of a grey image (structure tensor smoothed by
        ``sigma_mm``), stretched over ``rect`` = (min_x, min_y, width_mm, height_mm). ``pixels``:
        ``width * height`` values, row 0 at the top; ``bits`` 8, 16 or 32 (floats)."""
        ctype = {8: c_uint8, 16: c_uint16, 32: c_float}.get(bits)
        if ctype is None:
            raise ValueError("bits: expected 8, 16 or 32, got {!r}".format(bits))
        n = int(width) * int(height)
        np = numpy_module()
        if np is not None and isinstance(pixels, np.ndarray):
            pixels = pixels.ravel().tolist()
        values = list(pixels)
        if len(values) != n:
            raise ValueError("pixels: expected width * height = {} values, got {}".format(n, len(values)))
        buffer = (ctype * max(1, n))(*values)
        min_x, min_y, w, h = (float(v) for v in rect)
        return cls._create(
            _lib.decayfab_field_new_gray_pixels, ctypes.cast(buffer, c_void_p), width, height, bits, min_x, min_y, w, h, float(sigma_mm)
        )

    @classmethod
    def samples(cls, points, angles_deg, power=2.0):
        """Interpolating crosses given at sample ``points`` (angles in degrees) by inverse-distance
        weighting with exponent ``power``."""
        pts = Points(points)
        angles, n, _keep = doubles_in(angles_deg)
        if n != pts.count:
            raise ValueError("angles_deg: expected one angle per point ({}), got {}".format(pts.count, n))
        return cls._create(_lib.decayfab_field_new_samples, pts.pointer, angles, pts.count, float(power))

    @classmethod
    def principal_stress(cls, function):
        """The first principal stress direction of ``function(x_mm, y_mm) -> (sxx, syy, sxy)``,
        called (on the calling thread, one call at a time) by later calls that evaluate the field."""
        cb = _stress_callback(function)
        return cls._create(_lib.decayfab_field_new_principal_stress, cb.c_function, None, keep=(cb,))

    def rotated(self, offset_deg):
        """This field turned by ``offset_deg`` counter-clockwise (the medial pattern meshes with
        the field rotated by 45°)."""
        return Field._create(_lib.decayfab_field_new_rotated, self._handle(), float(offset_deg), keep=self._keep)

    @classmethod
    def mesh_angles(cls, mesh, angles_deg):
        """One cross angle per vertex of ``mesh`` (degrees), blended inside the faces."""
        from .mesh import Mesh

        angles, n, _keep = doubles_in(angles_deg)
        return cls._create(_lib.decayfab_field_new_mesh_angles, handle_of(mesh, Mesh, "mesh"), angles, n, keep=mesh._keep)

    @classmethod
    def smoothed(cls, mesh, field, progress=None, **options):
        """``field`` sampled at the vertices of ``mesh`` and smoothed into a per-vertex cross field;
        keyword options are the fields of decayfab_cross_field_options."""
        from .mesh import Mesh

        o = default_options(_native.CrossFieldOptions, _lib.decayfab_cross_field_options_default, options, "cross field options")
        cb = ProgressCallback(progress)
        keep = mesh._keep + field._keep
        out = c_void_p()
        call_checked(keep + (cb,), _lib.decayfab_field_new_smoothed, handle_of(mesh, Mesh, "mesh"), handle_of(field, Field, "field"), ctypes.byref(o), cb.c_function, None, ctypes.byref(out))
        result = cls.__new__(cls)
        Handle.__init__(result, out.value, keep)
        return result

    def evaluate(self, points):
        """The cross angle (degrees in [0, 90)) at each point."""
        pts = Points(points)
        out = DoublesOut(pts.count, pts.numpy)
        call_checked(self._keep, _lib.decayfab_field_evaluate, self._handle(), pts.pointer, pts.count, out.pointer)
        return out.value()

    def confidence(self, points):
        """How well the field is defined at each point, in [0, 1]."""
        pts = Points(points)
        out = DoublesOut(pts.count, pts.numpy)
        call_checked(self._keep, _lib.decayfab_field_confidence, self._handle(), pts.pointer, pts.count, out.pointer)
        return out.value()

    def vertex_angles(self, numpy=None):
        """The per-vertex angles (degrees) of a field made on a mesh."""
        return borrowed(_lib.decayfab_field_vertex_angles, self._handle(), c_double, 1, numpy)

    def singularities(self):
        """The singular faces of a field made on a mesh: a list of dicts with ``xy`` (the face
        centroid, mm), ``index`` (in turns: +0.25 for +1/4) and ``face``."""
        return _singularities(_lib.decayfab_field_singularities, self._handle())

    @property
    def cross_report(self):
        """The solver report of :meth:`smoothed` (decayfab_cross_field_report) as a dict."""
        return struct_at(_lib.decayfab_field_cross_report, self._handle(), _native.CrossFieldReport)


def _singularities(function, handle):
    xy = ctypes.POINTER(c_double)()
    quarters = ctypes.POINTER(c_int32)()
    faces = ctypes.POINTER(c_int32)()
    count = ctypes.c_size_t(0)
    function(handle, ctypes.byref(xy), ctypes.byref(quarters), ctypes.byref(faces), ctypes.byref(count))
    return [{"xy": (xy[2 * i], xy[2 * i + 1]), "index": quarters[i] / 4.0, "face": faces[i]} for i in range(count.value)]

