"""``python -m pt_active_mount`` and the ``pt-active-mount`` command.

``--version`` is answered here, before the command line (and python-control, scipy and
matplotlib with it) is imported: printing a line costs a tenth of ``import control``.
"""

import sys

__all__: list[str] = []


def main() -> None:
    """Console-script entry point: ``--version`` at once, everything else by the CLI."""
    if sys.argv[1:] == ["--version"]:
        from . import __version__
        print(f"pt-active-mount {__version__}")
        sys.exit(0)
    from .presentation.cli import main_entry
    main_entry()


if __name__ == "__main__":
    main()
