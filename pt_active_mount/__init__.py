"""pt_active_mount: 6-DOF powertrain mounting systems with spectrally-varying passive and
active mounts, built on the Python Control Systems Library.

Unit strings (`pt_active_mount.units`) are read at every edge a user types into, the
constructors included.  The package is layered; data flows one way, and each layer imports only from
the layers before it (a test keeps it so):

1. `pt_active_mount.elements`: mount elements, K(s) = force / compression;
2. `pt_active_mount.model`: body, mounts, kinematics, the system and its arrays;
3. `pt_active_mount.formulations`: first-order form, extended matrices, state space;
4. `pt_active_mount.analyses`: modes, responses, statics, decoupling, actuator, time domain;
5. `pt_active_mount.studies`: sweeps, layout optimisation, tolerance studies;
6. `pt_active_mount.io`: system files, measurement files, built-in examples;
7. `pt_active_mount.presentation`: figures, the report, the command line.

Everything public is importable from this namespace; see ``docs/architecture.md``
for the map from the paper's equations to the functions and ``docs/conventions.md``
for the sign conventions.
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

from . import (
    analyses,
    elements,
    errors,
    formulations,
    io,
    model,
    presentation,
    results,
    studies,
    units,
    validation,
)
from .analyses import *  # noqa: F401,F403
from .elements import *  # noqa: F401,F403
from .errors import *  # noqa: F401,F403
from .formulations import *  # noqa: F401,F403
from .io import *  # noqa: F401,F403
from .model import *  # noqa: F401,F403
from .presentation import *  # noqa: F401,F403
from .results import *  # noqa: F401,F403
from .studies import *  # noqa: F401,F403
from .units import *  # noqa: F401,F403
from .validation import *  # noqa: F401,F403

try:
    __version__ = _version("pt_active_mount")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = (errors.__all__ + units.__all__ + validation.__all__ + results.__all__ + elements.__all__
           + model.__all__ + formulations.__all__ + analyses.__all__ + studies.__all__
           + io.__all__ + presentation.__all__)
