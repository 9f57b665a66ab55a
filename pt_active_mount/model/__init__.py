"""The model: the rigid body, its mounts, their kinematics (Eqs. 16-22), the system and its arrays.

body, engine (the engine a system carries), kinematics, mounts, assembly (the system or many variants as arrays),
receivers (ModalReceiver), system (MountingSystem), parameters (named parameters of a system).

Nothing is imported here: the names users call are in ``pt_active_mount`` (loaded lazily),
the kernels in ``pt_active_mount.core``; a module is imported when first used.
"""

__all__: list[str] = []
