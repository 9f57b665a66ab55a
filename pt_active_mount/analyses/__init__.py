"""Analyses of a system: modes (Eqs. 31-32), responses (Eqs. 3, 33), statics, load cases,
decoupling, actuator design, the engine as an excitation, time simulation, and
frequency-based substructuring onto a receiver, and the settings an analysis takes
from the system."""

from . import (
           actuator,
           decoupling,
           engine,
           load_cases,
           modes,
           responses,
           statics,
           timedomain,
)
from .actuator import *  # noqa: F401,F403
from .adaptive import *  # noqa: F401,F403
from .decoupling import *  # noqa: F401,F403
from .engine import *  # noqa: F401,F403
from .feedback import *  # noqa: F401,F403
from .load_cases import *  # noqa: F401,F403
from .modes import *  # noqa: F401,F403
from .responses import *  # noqa: F401,F403
from .secondary import *  # noqa: F401,F403
from .settings import *  # noqa: F401,F403
from .statics import *  # noqa: F401,F403
from .substructuring import *  # noqa: F401,F403
from .timedomain import *  # noqa: F401,F403

__all__ = (modes.__all__ + responses.__all__ + statics.__all__ + decoupling.__all__ +
           actuator.__all__ + engine.__all__ + timedomain.__all__ + load_cases.__all__ +
           feedback.__all__ + secondary.__all__ + adaptive.__all__ + substructuring.__all__ +
           settings.__all__)
