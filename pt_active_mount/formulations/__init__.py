"""The paper's formulations of a system: the first-order form (Eq. 28), the extended
matrices (Eq. 27) and the MIMO state space built with control.interconnect."""

from . import extended, first_order, statespace
from .extended import *  # noqa: F401,F403
from .first_order import *  # noqa: F401,F403
from .statespace import *  # noqa: F401,F403

__all__ = (first_order.__all__ + extended.__all__ + statespace.__all__)
