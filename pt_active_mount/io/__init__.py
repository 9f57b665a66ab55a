"""Input and output: system files (TOML), measurement files (CSV), receptance files, built-in
examples,
Nastran and Adams decks."""

from . import (
           adams,
           examples,
           files,
           load_case_file,
           measurements,
           nastran,
           receptance_file,
           system_file,
)
from .adams import *  # noqa: F401,F403
from .examples import *  # noqa: F401,F403
from .files import *  # noqa: F401,F403
from .load_case_file import *  # noqa: F401,F403
from .measurements import *  # noqa: F401,F403
from .nastran import *  # noqa: F401,F403
from .receptance_file import *  # noqa: F401,F403
from .system_file import *  # noqa: F401,F403

__all__ = (files.__all__ + system_file.__all__ + measurements.__all__ +
           examples.__all__ + nastran.__all__ + adams.__all__ + load_case_file.__all__ +
           receptance_file.__all__)
