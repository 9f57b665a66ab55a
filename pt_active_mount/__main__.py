"""``python -m pt_active_mount``: the same as the ``pt-active-mount`` command."""

import sys

from .presentation.cli import main

sys.exit(main())
