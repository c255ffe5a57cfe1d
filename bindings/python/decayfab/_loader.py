"""Finds and opens the decayfab shared library (ctypes only).

Search order, first hit wins:

1. the library bundled in this package's folder (what the wheel installs; copying the library
   next to ``__init__.py`` does the same for a Rhino/Grasshopper scripts folder);
2. the environment variable ``DECAYFAB_LIBRARY``: the absolute path of the library file (a
   relative path is refused, and a path to a missing file is an error, not a reason to go on);
3. the system's search for the versioned file name (``libdecayfab.so.X.Y``, then
   ``libdecayfab.so``, on Linux: ``LD_LIBRARY_PATH``, the loader cache, the system folders;
   ``libdecayfab.X.Y.dylib`` on macOS: the absolute folders of ``DYLD_LIBRARY_PATH`` and
   ``DYLD_FALLBACK_LIBRARY_PATH``, /usr/local/lib, /opt/homebrew/lib; ``decayfab-X.Y.dll`` on
   Windows: the application's folder, System32 and folders added with
   ``os.add_dll_directory``).

Nothing is looked up relative to the working directory or to a source tree: a library planted
in a scripts folder or a download folder is never loaded by accident. (On macOS, dyld would
search the working directory for a bare file name, so the folders are tried one by one with
full paths.)

A failure raises :class:`DecayfabLoadError` listing every place tried.
"""

import ctypes
import os
import sys

from . import constants

ENV_VAR = "DECAYFAB_LIBRARY"
#: The library's major and minor version this package was written for (the ABI, before 1.0).
ABI_VERSION = (constants.DECAYFAB_VERSION_MAJOR, constants.DECAYFAB_VERSION_MINOR)
_MACOS_FOLDERS = ("/usr/local/lib", "/opt/homebrew/lib", "/usr/lib")


class DecayfabLoadError(ImportError):
    """The decayfab library could not be found, opened, or is of another version."""


def library_file_names(platform=None, abi=ABI_VERSION):
    """The file names of the library on ``platform`` (default: this one), preferred first: the
    versioned release name, then the name cargo builds."""
    platform = sys.platform if platform is None else platform
    major, minor = abi
    if platform.startswith("win"):
        return ["decayfab-{}.{}.dll".format(major, minor), "decayfab.dll"]
    if platform == "darwin":
        return ["libdecayfab.{}.{}.dylib".format(major, minor), "libdecayfab.dylib"]
    return ["libdecayfab.so.{}.{}".format(major, minor), "libdecayfab.so"]


def _package_dir():
    return os.path.dirname(os.path.abspath(__file__))


def _absolute_folders(value):
    """The absolute folders of a PATH-like variable (relative and empty entries dropped)."""
    return [p for p in (value or "").split(os.pathsep) if p and os.path.isabs(p)]


def candidates(environ=None, package_dir=None, platform=None):
    """The places to try, in order, as ``(path_or_name, why)``: a path is tried if the file
    exists; a bare file name (the system search on Linux and Windows) is given to the
    platform's loader. Stops after ``$DECAYFAB_LIBRARY`` when that is set."""
    environ = os.environ if environ is None else environ
    package_dir = _package_dir() if package_dir is None else package_dir
    platform = sys.platform if platform is None else platform
    names = library_file_names(platform)
    found = [(os.path.join(package_dir, n), "bundled") for n in names]
    explicit = environ.get(ENV_VAR)
    if explicit:
        return found + [(explicit, "$" + ENV_VAR)]
    if platform == "darwin":
        folders = _absolute_folders(environ.get("DYLD_LIBRARY_PATH"))
        folders += _absolute_folders(environ.get("DYLD_FALLBACK_LIBRARY_PATH")) or list(_MACOS_FOLDERS)
        found += [(os.path.join(f, n), "system search") for f in folders for n in names]
    else:
        found += [(n, "system search") for n in names]
    return found


def _describe(tried):
    return "\n".join("  - {} ({})".format(p, why) for p, why in tried)


def find_library(environ=None, package_dir=None, platform=None, opener=None):
    """Opens the first candidate that exists (or, for a bare name, that the system loader
    finds) and returns ``(path_or_name, library)``. Raises DecayfabLoadError listing the places
    tried; an explicit ``$DECAYFAB_LIBRARY`` that is relative or missing is an error."""
    environ = os.environ if environ is None else environ
    opener = open_library if opener is None else opener
    tried = candidates(environ, package_dir, platform)
    not_found = []
    for path, why in tried:
        if why == "$" + ENV_VAR:
            if not os.path.isabs(path):
                raise DecayfabLoadError(
                    "decayfab: ${} must be an absolute path, got {!r} (a relative path would be looked up in the "
                    "working directory)".format(ENV_VAR, path)
                )
            if not os.path.isfile(path):
                raise DecayfabLoadError(
                    "decayfab: the file named by ${} does not exist: {}\n(bundled library looked for first:\n{})".format(
                        ENV_VAR, path, _describe(not_found)
                    )
                )
            return path, opener(path)
        if why == "system search" and not os.path.isabs(path):
            try:
                return path, opener(path)
            except DecayfabLoadError as e:
                not_found.append((path, "{}: {}".format(why, e.__cause__ or e)))
                continue
        if os.path.isfile(path):
            return path, opener(path)
        not_found.append((path, why))
    raise DecayfabLoadError(
        "decayfab: library not found; tried:\n{}\n(install the decayfab wheel, which bundles the library, or set {} to the "
        "library's absolute path)".format(_describe(not_found), ENV_VAR)
    )


def open_library(path):
    """Opens the library at ``path`` with ctypes (a DecayfabLoadError names the path on failure)."""
    try:
        return ctypes.CDLL(path)
    except OSError as e:
        raise DecayfabLoadError("decayfab: cannot open {}: {}".format(path, e)) from e


def loaded_file(library, symbol="decayfab_version"):
    """The file the system loaded ``library`` from (where the system search found it), or None
    where the platform cannot say."""
    try:
        if sys.platform.startswith("win"):
            buffer = ctypes.create_unicode_buffer(32768)
            n = ctypes.windll.kernel32.GetModuleFileNameW(ctypes.c_void_p(library._handle), buffer, len(buffer))
            return buffer.value if n else None

        class DlInfo(ctypes.Structure):
            _fields_ = [("dli_fname", ctypes.c_char_p), ("dli_fbase", ctypes.c_void_p), ("dli_sname", ctypes.c_char_p), ("dli_saddr", ctypes.c_void_p)]

        libc = ctypes.CDLL(None)
        dladdr = libc.dladdr
        dladdr.argtypes = [ctypes.c_void_p, ctypes.POINTER(DlInfo)]
        dladdr.restype = ctypes.c_int
        info = DlInfo()
        address = ctypes.cast(getattr(library, symbol), ctypes.c_void_p)
        if dladdr(address, ctypes.byref(info)) and info.dli_fname:
            return os.path.realpath(os.fsdecode(info.dli_fname))
    except (AttributeError, OSError, ValueError):
        pass
    return None
