"""videt: stereo camera -> depth -> bas-relief -> haptic exploration, in Python with NumPy.

The extension videt._videt holds everything; this package re-exports it (docs/python.md).
"""
from ._videt import (  # noqa: F401
    Error,
    LiveSession,
    ParameterError,
    ReliefModel,
    Rectifier,
    StereoMatcher,
    evaluate,
    explore,
    read_disparity,
    read_image,
    read_pfm,
    read_scene,
    run,
    to_gray,
    write_image,
    write_pfm,
)
from ._videt import __doc__  # noqa: F401,E402

__all__ = [
    "Error", "LiveSession", "ParameterError", "ReliefModel", "Rectifier", "StereoMatcher", "evaluate", "explore",
    "read_disparity", "read_image", "read_pfm", "read_scene", "run", "to_gray", "write_image", "write_pfm",
]
