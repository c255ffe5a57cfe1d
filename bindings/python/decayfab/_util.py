"""Shared machinery of the Pythonic layer: handle ownership, point arrays in and out (plain
sequences, or numpy arrays when numpy is installed), and Python callables as C callbacks."""

import ctypes
import math
import os
from array import array
from ctypes import c_double, c_int32, c_void_p

from . import _native
from .errors import CancelledError, DecayfabError

try:  # numpy is optional: accepted (and returned for numpy inputs) where present
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the host
    _np = None


def numpy_module():
    """numpy if it is installed (and not disabled by the tests), else None."""
    return _np


class Handle:
    """Owns one C handle: ``close()`` (or leaving a ``with`` block, or garbage collection)
    calls the C ``_free`` function once. A closed object raises ValueError when used.

    ``_keep`` holds the Python objects the C side may still call into (callbacks) for as long
    as this handle lives; derived handles inherit it."""

    _free_name = None  # the C function releasing this kind of handle

    def __init__(self, pointer, keep=()):
        if not pointer:
            raise DecayfabError(None, "decayfab returned a NULL handle")
        self._ptr = pointer
        self._keep = tuple(keep)
        self._free = getattr(_native.lib, self._free_name)

    @classmethod
    def _create(cls, constructor, *arguments, keep=()):
        """Calls ``constructor(*arguments, &out)`` and wraps ``out`` (errors raise)."""
        out = c_void_p()
        call_checked(keep, constructor, *arguments, ctypes.byref(out))
        self = cls.__new__(cls)
        Handle.__init__(self, out.value, keep)
        return self

    def _handle(self):
        """The C handle, for one call (ValueError once closed)."""
        if self._ptr is None:
            raise ValueError("this {} is closed".format(type(self).__name__))
        return c_void_p(self._ptr)

    @property
    def closed(self):
        return self._ptr is None

    def close(self):
        """Releases the C handle (idempotent)."""
        pointer, self._ptr = getattr(self, "_ptr", None), None
        if pointer:
            self._free(pointer)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # at interpreter shutdown the library may be gone already
            pass

    def __repr__(self):
        state = "closed" if self._ptr is None else "0x{:x}".format(self._ptr)
        return "<decayfab.{} {}>".format(type(self).__name__, state)


def choice(table, value, argument):
    """``table[value]`` for a user's keyword choice; ValueError naming the argument otherwise."""
    try:
        return table[value]
    except (KeyError, TypeError):
        raise ValueError("{}: expected one of {}, got {!r}".format(argument, ", ".join(map(repr, table)), value)) from None


def struct_dict(value):
    """The fields of a ctypes struct as a dict, without ``struct_size``."""
    return {f: getattr(value, f) for f, _t in type(value)._fields_ if f != "struct_size"}


def set_fields(value, overrides, argument):
    """Sets the ctypes struct's fields named by ``overrides`` (TypeError for unknown names or a
    string given for a number; strings become UTF-8 bytes) and returns ``value``."""
    names = {f for f, _t in type(value)._fields_ if f != "struct_size"}
    for key, v in overrides.items():
        if key not in names:
            raise TypeError("{}: unknown option {!r} (known: {})".format(argument, key, ", ".join(sorted(names))))
        if isinstance(v, (bytes, str)) and not isinstance(getattr(value, key), (bytes, type(None))):
            raise TypeError("{}.{}: expected a number, got {!r}".format(argument, key, v))
        if isinstance(v, str):
            v = v.encode("utf-8")
        setattr(value, key, v)
    return value


def default_options(cls, default_function, overrides, argument):
    """``cls`` (an options struct) filled by its C ``_default`` function, then ``overrides``."""
    value = cls()
    value.struct_size = ctypes.sizeof(cls)
    default_function(ctypes.byref(value))
    return set_fields(value, overrides, argument)


def handle_of(value, cls, argument):
    """The C handle of ``value``, which must be a live ``cls``."""
    if not isinstance(value, cls):
        raise TypeError("{}: expected a {}, got {!r}".format(argument, cls.__name__, value))
    return value._handle()


# ---------------------------------------------------------------------------------------------
# Callbacks


class DensityCallback:
    """A Python ``f(x_mm, y_mm) -> rho`` as a ``decayfab_density_fn``. An exception inside ``f``
    never reaches C: it is stored, the point reads NaN (ρ 0), later calls return 0 at once,
    and the Python call that made the library evaluate the map re-raises it."""

    def __init__(self, function):
        if not callable(function):
            raise TypeError("a density function must be callable, got {!r}".format(function))
        self.function = function
        self.error = None

        def trampoline(_user_data, x, y):
            if self.error is not None:
                return 0.0
            try:
                return float(function(x, y))
            except BaseException as e:  # noqa: B902 - KeyboardInterrupt must not cross into C either
                self.error = e
                return math.nan

        self.c_function = _native.DENSITY_FN(trampoline)

    def take_error(self):
        error, self.error = self.error, None
        return error


class ProgressCallback:
    """A Python ``progress(fraction)`` as a ``decayfab_progress_fn``: returning ``False``
    cancels (any other value, ``None`` included, goes on). An exception inside it cancels the
    call and is re-raised when the call returns (instead of CancelledError)."""

    def __init__(self, function):
        if function is not None and not callable(function):
            raise TypeError("progress must be callable or None, got {!r}".format(function))
        self.function = function
        self.error = None
        if function is None:
            self.c_function = _native.PROGRESS_FN()  # NULL: no reporting
            return

        def trampoline(_user_data, fraction):
            if self.error is not None:
                return 1
            try:
                return 1 if function(fraction) is False else 0
            except BaseException as e:  # noqa: B902
                self.error = e
                return 1

        self.c_function = _native.PROGRESS_FN(trampoline)

    def take_error(self):
        error, self.error = self.error, None
        return error


def _pending_error(callbacks):
    error = None
    for cb in callbacks:
        if callable(getattr(cb, "take_error", None)):  # DensityCallback, ProgressCallback, stress...
            e = cb.take_error()
            error = error or e
    return error


def call_checked(callbacks, function, *arguments):
    """Calls a status-returning C function; an exception raised inside one of ``callbacks``
    during the call is re-raised (chained to the library's error, if the call failed too)."""
    try:
        function(*arguments)
    except DecayfabError as failure:
        error = _pending_error(callbacks)
        if error is not None:
            raise error from (None if isinstance(failure, CancelledError) else failure)
        raise
    error = _pending_error(callbacks)
    if error is not None:
        raise error


def run_with_progress(progress, function, *arguments, keep=()):
    """Calls ``function(*arguments, progress_fn, NULL)`` with ``progress`` (a callable or None)
    as the C progress callback, re-raising an exception raised inside it."""
    cb = ProgressCallback(progress)
    call_checked(tuple(keep) + (cb,), function, *arguments, cb.c_function, None)


# ---------------------------------------------------------------------------------------------
# Arrays


class Points:
    """Points given by the caller as a C ``double xy[2 * count]``.

    Accepts a numpy array of shape (n, 2) or (n, 3) (z ignored) — passed without a copy when it
    is C-contiguous float64 (n, 2) — or any sequence of points, each a pair ``(x, y)``, a longer
    sequence (z ignored), or an object with ``X`` and ``Y`` attributes (RhinoCommon Point3d)."""

    def __init__(self, points, argument="points"):
        np = numpy_module()
        self.numpy = np is not None and isinstance(points, np.ndarray)
        if self.numpy:
            a = np.asarray(points, dtype=np.float64)
            if a.ndim != 2 or a.shape[1] < 2:
                raise ValueError("{}: expected an array of shape (n, 2), got {}".format(argument, a.shape))
            self._keep = np.ascontiguousarray(a[:, :2])
            self.count = self._keep.shape[0]
            self.pointer = self._keep.ctypes.data_as(_native.P_DOUBLE)
            return
        flat = array("d")
        for i, p in enumerate(points):
            if hasattr(p, "X") and hasattr(p, "Y"):
                flat.append(float(p.X))
                flat.append(float(p.Y))
                continue
            try:
                flat.append(float(p[0]))
                flat.append(float(p[1]))
            except (TypeError, IndexError, ValueError) as e:
                raise TypeError("{}[{}]: expected a point (x, y), got {!r}".format(argument, i, p)) from e
        self.count = len(flat) // 2
        self._keep = flat
        self.pointer = doubles_pointer(flat)


def doubles_pointer(values):
    """A ``double *`` into an ``array('d')`` (NULL when empty)."""
    if len(values) == 0:
        return None
    return (c_double * len(values)).from_buffer(values)


def doubles_in(values):
    """A sequence (or numpy array) of numbers as ``(double *, count, keepalive)``."""
    a = array("d", (float(v) for v in values)) if values is not None else array("d")
    return doubles_pointer(a), len(a), a


class DoublesOut:
    """A ``double[count]`` output, returned as a list (or a numpy array if ``numpy``)."""

    def __init__(self, count, numpy=False):
        np = numpy_module() if numpy else None
        if np is not None:
            self._value = np.empty(count, dtype=np.float64)
            self.pointer = self._value.ctypes.data_as(_native.P_DOUBLE)
        else:
            self._value = array("d", bytes(8 * count))
            self.pointer = doubles_pointer(self._value)

    def value(self):
        return self._value if not isinstance(self._value, array) else self._value.tolist()


class Int32Out:
    """An ``int32_t[count]`` output."""

    def __init__(self, count):
        self._value = array("i", bytes(4 * count))  # C int is int32_t on every supported platform
        self.pointer = (c_int32 * count).from_buffer(self._value) if count else None

    def values(self):
        return self._value.tolist()


def path_bytes(path):
    """A path (str, bytes or os.PathLike) as the UTF-8 bytes the C API takes."""
    p = os.fspath(path)
    return p if isinstance(p, bytes) else p.encode("utf-8")


# ---------------------------------------------------------------------------------------------
# Arrays out of the library (copied into Python objects; the C memory stays the handle's)


def rows(flat, width, numpy=None, dtype="float64"):
    """A flat sequence as rows of ``width``: a numpy array (n, width) when ``numpy`` (default:
    when numpy is installed), else a list of tuples (``width`` 1: a flat list)."""
    np = numpy_module() if numpy is not False else None
    if numpy and np is None:
        raise RuntimeError("numpy is not installed")
    if np is not None:
        a = np.array(flat, dtype=dtype)
        return a if width == 1 else a.reshape(-1, width)
    values = list(flat)
    if width == 1:
        return values
    return [tuple(values[i : i + width]) for i in range(0, len(values), width)]


def borrowed(function, handle, ctype, width=1, numpy=None, extra=()):
    """Calls an accessor ``function(handle, *extra, const T **out, size_t *out_count)`` and copies
    the ``width * count`` values out (see :func:`rows`)."""
    pointer = ctypes.POINTER(ctype)()
    count = ctypes.c_size_t(0)
    function(handle, *extra, ctypes.byref(pointer), ctypes.byref(count))
    n = width * count.value
    flat = pointer[:n] if n else []
    return rows(flat, width, numpy, _DTYPES.get(ctype, "float64"))


_DTYPES = {c_double: "float64", c_int32: "int32", ctypes.c_uint32: "uint32", ctypes.c_uint64: "uint64", ctypes.c_size_t: "uint64"}


def copied(function, arguments, ctype, width=1, numpy=None):
    """Runs a caller-buffer function ``function(*arguments, T *buffer, size_t capacity, size_t
    *out_len)`` twice (size, then values) and returns the values as :func:`rows` of ``width``."""
    from .errors import BufferTooSmallError

    length = ctypes.c_size_t(0)
    try:
        function(*arguments, None, 0, ctypes.byref(length))
    except BufferTooSmallError:
        pass
    buffer = (ctype * max(1, length.value))()
    function(*arguments, buffer, length.value, ctypes.byref(length))
    return rows(buffer[: length.value], width, numpy, _DTYPES.get(ctype, "float64"))


def struct_at(function, handle, cls):
    """Calls ``function(handle, const S **out)`` and returns a copy of the struct as a dict."""
    pointer = ctypes.POINTER(cls)()
    function(handle, ctypes.byref(pointer))
    return struct_dict(pointer.contents)


def filled(function, handle, cls, *extra):
    """Calls ``function(handle, *extra, S *out)`` with ``struct_size`` set; returns a dict."""
    value = cls()
    if any(f == "struct_size" for f, _t in cls._fields_):
        value.struct_size = ctypes.sizeof(cls)
    function(handle, *extra, ctypes.byref(value))
    return struct_dict(value)


def writable_doubles(buffer, argument):
    """A ``double *`` into a caller's writable buffer (numpy array, ``array('d')``, bytearray,
    memoryview...) without copying, and its capacity in doubles."""
    try:
        view = memoryview(buffer)
    except TypeError:
        raise TypeError("{}: expected a writable buffer of doubles (numpy array, array('d')...), got {!r}".format(argument, type(buffer).__name__)) from None
    if view.readonly:
        raise TypeError("{}: the buffer is read-only".format(argument))
    if not view.c_contiguous:
        raise ValueError("{}: the buffer must be C-contiguous".format(argument))
    if view.format not in ("d", "<d", "=d", "@d", "B", "b", "c"):
        raise TypeError("{}: expected doubles (format 'd'), got format {!r}".format(argument, view.format))
    capacity = view.nbytes // 8
    if capacity == 0:
        return None, 0
    return (c_double * capacity).from_buffer(view.cast("B") if view.format != "B" else view), capacity
