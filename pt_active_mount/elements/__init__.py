"""Mount elements: K(s) = force / compression along one axis (paper Eqs. 2, 4-11).

base (the element contract), analytic (rubber, rational, parallel active),
hydraulic (passive and active hydraulic mounts), tables (measured tables,
structural damping, amplitude tables), static_curves (nonlinear force-deflection curves),
fitting (rational fits of measured data).

Nothing is imported here: the names users call are in ``pt_active_mount`` (loaded lazily),
the kernels in ``pt_active_mount.core``; a module is imported when first used.
"""

__all__: list[str] = []
