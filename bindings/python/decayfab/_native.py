"""The raw C API through ctypes: constants, structs, callback types and a declaration
(restype and argtypes) for every function of include/decayfab.h.

Importing this module loads the library (see _loader) and checks its version against the
header version this binding was written for. Functions returning an ``int32_t`` status are
declared with an ``errcheck`` that raises the matching :class:`~decayfab.errors.DecayfabError`
carrying the library's message; nothing else is wrapped here (the Pythonic layer is in
shape.py, mapping.py...).

The declarations live in _declarations.py, generated from the header by
tools/gen_native.py (tests/test_generated.py fails when it is out of date;
tests/test_declarations.py checks them against the header independently).
"""

import ctypes
import os
from ctypes import c_int32, c_size_t, c_uint32

from . import _loader
from .errors import error_for

from . import constants

# The include/decayfab.h this binding was written for (its DECAYFAB_VERSION_* macros).
HEADER_VERSION = (constants.DECAYFAB_VERSION_MAJOR, constants.DECAYFAB_VERSION_MINOR, constants.DECAYFAB_VERSION_PATCH)

# Structs, callback types and FUNCTIONS, generated from the header by tools/gen_native.py.
from ._declarations import *  # noqa: E402,F401,F403
from ._declarations import CALLBACKS, FUNCTIONS, STATUS, STRUCTS  # noqa: E402,F401


def last_error_message(lib):
    """The calling thread's last error message (empty if none)."""
    length = c_size_t(0)
    lib.decayfab_last_error_message(None, 0, ctypes.byref(length))
    buffer = ctypes.create_string_buffer(length.value + 1)
    if lib.decayfab_last_error_message(buffer, len(buffer), ctypes.byref(length)) != 0:
        return "(the error message could not be read)"
    return buffer.value.decode("utf-8", errors="replace")


def version_tuple(packed):
    """(major, minor, patch) of a packed ``decayfab_version()`` value."""
    return (packed >> 16, (packed >> 8) & 0xFF, packed & 0xFF)


def compatible(library, header=HEADER_VERSION):
    """Whether a library of version ``library`` serves a binding written for ``header``: before
    1.0 the same major and minor (a minor may break the ABI), from 1.0 the same major and at
    least the header's minor."""
    if library[0] != header[0]:
        return False
    if header[0] == 0:
        return library[1] == header[1]
    return library[1] >= header[1]


def _declare(lib, path):
    lib.decayfab_version.restype = c_uint32
    lib.decayfab_version.argtypes = []
    version = version_tuple(lib.decayfab_version())
    if not compatible(version):
        raise _loader.DecayfabLoadError(
            "decayfab: {} is version {}.{}.{}, but this Python binding was written for {}.{}.x "
            "(header {}.{}.{}); use the library and the bindings of one release".format(path, *version, *HEADER_VERSION[:2], *HEADER_VERSION)
        )

    def errcheck(result, function, arguments):
        if result != 0:
            raise error_for(result, last_error_message(lib))
        return result

    for name, restype, argtypes in FUNCTIONS:
        try:
            function = getattr(lib, name)
        except AttributeError:
            raise _loader.DecayfabLoadError(
                "decayfab: {} (version {}.{}.{}) lacks {}: library and bindings come from different builds".format(path, *version, name)
            ) from None
        function.argtypes = argtypes
        if restype is STATUS:
            function.restype = c_int32
            function.errcheck = errcheck
        else:
            function.restype = restype
    return version


#: The library, every function declared.
_found, lib = _loader.find_library()
#: Where the library was loaded from (the file the system search found, where it can tell).
library_path = _found if os.path.isabs(_found) else (_loader.loaded_file(lib) or _found)
#: The library's (major, minor, patch).
library_version = _declare(lib, library_path)
