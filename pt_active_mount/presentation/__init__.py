"""Presentation: figures, mode-shape pictures, the report and the command line."""

from .plots import *  # noqa: F401,F403
from .mode_shapes import *  # noqa: F401,F403
from .report import *  # noqa: F401,F403

from . import plots, mode_shapes, report

__all__ = (plots.__all__ + mode_shapes.__all__ + report.__all__)
