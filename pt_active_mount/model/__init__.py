"""The model: the rigid body, its mounts, their kinematics (Eqs. 16-22), the system and its arrays.

body, engine (the engine a system carries), kinematics, mounts, assembly (the system or many variants as arrays),
receivers (ModalReceiver), system (MountingSystem), parameters (named parameters of a system)."""

from . import assembly, body, engine, kinematics, mounts, parameters, receivers, system
from .assembly import *  # noqa: F401,F403
from .body import *  # noqa: F401,F403
from .engine import *  # noqa: F401,F403
from .kinematics import *  # noqa: F401,F403
from .mounts import *  # noqa: F401,F403
from .parameters import *  # noqa: F401,F403
from .receivers import *  # noqa: F401,F403
from .system import *  # noqa: F401,F403

__all__ = (body.__all__ + engine.__all__ + kinematics.__all__ + mounts.__all__ + assembly.__all__ +
           system.__all__ + parameters.__all__ + receivers.__all__)
