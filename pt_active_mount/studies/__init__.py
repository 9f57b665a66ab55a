"""Studies of many variants: batched sweeps, layout optimisation, tolerance studies."""

from . import optimisation, sweeps, tolerances
from .optimisation import *  # noqa: F401,F403
from .sweeps import *  # noqa: F401,F403
from .tolerances import *  # noqa: F401,F403

__all__ = (sweeps.__all__ + optimisation.__all__ + tolerances.__all__)
