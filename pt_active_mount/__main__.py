"""``python -m pt_active_mount``: the same as the ``pt-active-mount`` command."""

from .presentation.cli import main_entry

__all__: list[str] = []

main_entry()
