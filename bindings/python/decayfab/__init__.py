"""decayfab for Python: density-graded continuous robot toolpaths, through the C library
(ctypes only; Python ≥ 3.9; numpy optional).

    import decayfab
    with decayfab.Shape.square(150) as shape, decayfab.Map.point((75, 75), radius=75) as rho:
        with decayfab.Material(rho, s_min=1.5, s_max=6.0) as material:
            print(material.total_length(shape))

The library is the one bundled in this package (the wheel), else $DECAYFAB_LIBRARY (an
absolute path), else the system's search for the versioned name; never a path relative to the
working directory (see _loader). Failures raise subclasses of :class:`DecayfabError` carrying
the library's message. Every stage is here too: dither, triangulate, delaunay, align,
quadrangulate (mesh.py), Field (field.py), Graph, tour, toolpath (toolpath.py); Rhino geometry
and .3dm files are in decayfab.rhino (needs rhino3dm, or Rhino itself).
"""

from . import _native, constants
from ._loader import DecayfabLoadError
from ._native import HEADER_VERSION, library_path, library_version
from .errors import (
    BufferTooSmallError,
    CancelledError,
    DecayfabError,
    DecayfabIOError,
    FormatError,
    InternalError,
    InvalidArgumentError,
    InvalidHandleError,
    NonFiniteError,
    NullArgumentError,
    OutOfRangeError,
)
from .field import Field
from .mapping import Map, Material
from .mesh import Mesh, PointSet, align, delaunay, dither, quadrangulate, triangulate
from .metric import Calibration, GreyImage, decay_fit, decay_series_csv, measure, write_decay_plot
from .pipeline import PipelineResult, Sample, pipeline_options, run_pipeline
from .shape import Shape
from .toolpath import Graph, Segment, Toolpath, Tour, toolpath, tour

#: The version of these bindings (that of the header they were written for).
__version__ = "{}.{}.{}".format(*HEADER_VERSION)

__all__ = [
    "Calibration",
    "GreyImage",
    "decay_fit",
    "decay_series_csv",
    "measure",
    "write_decay_plot",
    "BufferTooSmallError",
    "CancelledError",
    "DecayfabError",
    "DecayfabIOError",
    "DecayfabLoadError",
    "Field",
    "FormatError",
    "HEADER_VERSION",
    "InternalError",
    "InvalidArgumentError",
    "InvalidHandleError",
    "Map",
    "Material",
    "NonFiniteError",
    "NullArgumentError",
    "OutOfRangeError",
    "PipelineResult",
    "Sample",
    "Shape",
    "constants",
    "library_path",
    "library_version",
    "pipeline_options",
    "run_pipeline",
    "version_string",
    "Graph",
    "Mesh",
    "PointSet",
    "Segment",
    "Toolpath",
    "Tour",
    "align",
    "delaunay",
    "dither",
    "quadrangulate",
    "toolpath",
    "tour",
    "triangulate",
]


def version_string():
    """The library's version string, e.g. "0.1.0"."""
    return _native.lib.decayfab_version_string().decode("ascii")

