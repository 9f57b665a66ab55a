"""Analyses of a system: modes (Eqs. 31-32), the three frequency-response methods (Eqs. 1, 3,
33) and harmonic responses, statics, load cases, decoupling, actuator design, the engine as
an excitation, time simulation, loops and adaptive control, frequency-based substructuring
onto a receiver, and the settings an analysis takes from the system.

Nothing is imported here: the names users call are in ``pt_active_mount`` (loaded lazily),
the kernels in ``pt_active_mount.core``; a module is imported when first used.
"""

__all__: list[str] = []
