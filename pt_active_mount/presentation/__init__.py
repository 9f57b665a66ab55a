"""Presentation: figures, mode-shape pictures, the report and the command line."""

from . import mode_shapes, plots, report
from .mode_shapes import *  # noqa: F401,F403
from .plots import *  # noqa: F401,F403
from .report import *  # noqa: F401,F403

__all__ = (plots.__all__ + mode_shapes.__all__ + report.__all__)
