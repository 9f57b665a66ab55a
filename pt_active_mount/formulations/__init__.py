"""The paper's formulations of a system: the first-order form (Eq. 28), the extended
matrices (Eq. 27) and the MIMO state space built with control.interconnect.

Nothing is imported here: the names users call are in ``pt_active_mount`` (loaded lazily),
the kernels in ``pt_active_mount.core``; a module is imported when first used.
"""

__all__: list[str] = []
