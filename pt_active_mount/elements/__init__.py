"""Mount elements: K(s) = force / compression along one axis (paper Eqs. 2, 4-11).

base (the element contract), analytic (rubber, rational, parallel active),
hydraulic (passive and active hydraulic mounts), tables (measured tables,
structural damping, amplitude tables), static_curves (nonlinear force-deflection curves),
fitting (rational fits of measured data)."""

from . import actuators, analytic, base, fitting, hydraulic, static_curves, tables
from .actuators import *  # noqa: F401,F403
from .analytic import *  # noqa: F401,F403
from .base import *  # noqa: F401,F403
from .fitting import *  # noqa: F401,F403
from .hydraulic import *  # noqa: F401,F403
from .static_curves import *  # noqa: F401,F403
from .tables import *  # noqa: F401,F403

__all__ = (base.__all__ + tables.__all__ + analytic.__all__ + hydraulic.__all__ + fitting.__all__
           + static_curves.__all__ + actuators.__all__)
