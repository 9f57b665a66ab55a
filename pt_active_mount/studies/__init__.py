"""Studies of many variants: batched sweeps, layout optimisation, tolerance studies."""

from .sweeps import *  # noqa: F401,F403
from .optimisation import *  # noqa: F401,F403
from .tolerances import *  # noqa: F401,F403

from . import sweeps, optimisation, tolerances

__all__ = (sweeps.__all__ + optimisation.__all__ + tolerances.__all__)
