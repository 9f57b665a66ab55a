"""Input and output: units, system files (TOML), measurement files (CSV), built-in examples."""

from . import examples, files, measurements, system_file, units
from .examples import *  # noqa: F401,F403
from .files import *  # noqa: F401,F403
from .measurements import *  # noqa: F401,F403
from .system_file import *  # noqa: F401,F403
from .units import *  # noqa: F401,F403

__all__ = (files.__all__ + units.__all__ + system_file.__all__ + measurements.__all__ +
           examples.__all__)
