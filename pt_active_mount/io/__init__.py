"""Input and output: system files (TOML), measurement files (CSV), receptance files, built-in
examples,
Nastran and Adams decks.

Nothing is imported here: the names users call are in ``pt_active_mount`` (loaded lazily),
the kernels in ``pt_active_mount.core``; a module is imported when first used.
"""

__all__: list[str] = []
