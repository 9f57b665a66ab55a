"""Exceptions raised for invalid models and system files.

Every message names the parameter, the value it was given and the rule it
breaks, so that a user can fix the input without reading the source.
"""

__all__ = ["ModelError", "ModelTypeError", "SystemFileError", "OutputError", "ExecutorError",
           "NonPassiveWarning", "PlausibilityWarning", "PartialFileWarning"]


class ModelError(ValueError):
    """A model parameter has a value that breaks a rule of the physics or the format.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.Rubber(-1.0, 0.0)
    ... except pam.ModelError as error:
    ...     print(error)
    k = -1.0: must be >= 0
    """


class ModelTypeError(TypeError):
    """A model parameter has the wrong type (for example a string where a mount is expected).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.Rubber([280e3])
    ... except pam.ModelTypeError as error:
    ...     print(error)
    k = [280000.0]: must be a real number, not list
    """


class SystemFileError(ModelError):
    """A system file (TOML) cannot be read: bad syntax, unknown or missing keys, wrong units.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.parse_system('format = 2')
    ... except pam.SystemFileError as error:
    ...     print(error)
    <string>: file: missing key(s) ['name', 'body', 'mount']
    """


class OutputError(OSError):
    """A result cannot be written: the folder is missing, the path is a folder, no permission.

    Every write is atomic (a temporary file in the same folder, then a rename), so
    when this is raised the file that was there before is unchanged.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.write_system(pam.example("park-singh-passive"), "/no/such/folder/system.toml")
    ... except pam.OutputError as error:
    ...     print(error)
    path = '/no/such/folder/system.toml': the folder '/no/such/folder' does not exist
    """


class ExecutorError(RuntimeError):
    """An executor a study was given lost part of the work (a worker died past its retries).

    The message names the chunk and its variants; nothing partial is returned.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> class Lossy(ThreadPoolExecutor):
    ...     def map(self, *arguments):
    ...         raise ConnectionError("worker lost")
    >>> try:
    ...     pam.sweep(pam.example("park-singh-passive"), {"m1_z.k": np.linspace(2e5, 3e5, 4)},
    ...               chunk_size=2, executor=Lossy())
    ... except pam.ExecutorError as error:
    ...     print(str(error)[:70])
    sweep: chunk 0 of 2 (variants 0 to 1) failed on the executor Lossy: Co
    """


class NonPassiveWarning(UserWarning):
    """An element's passive path generates energy: its damping ``Im K(j w) / w`` is negative somewhere.

    Raised as a warning when such an element is built without ``allow_active=True``
    (a deliberately active path is legitimate; say so and it is labelled active).

    Examples
    --------
    >>> import warnings
    >>> import pt_active_mount as pam
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     element = pam.Rational([-30.0, 280e3], [1.0])
    >>> caught[0].category.__name__
    'NonPassiveWarning'
    >>> pam.Rational([-30.0, 280e3], [1.0], allow_active=True).passivity().passive
    False
    """


class PlausibilityWarning(UserWarning):
    """A result that is computed right but describes an implausible design.

    Commands beyond any real actuator's stroke, a target barely reduced while
    another output rises, a design held at its stroke limit over most of the
    band: the numbers are exact, the design is not one to build.  The message
    gives the numbers.

    Examples
    --------
    >>> import warnings
    >>> import pt_active_mount as pam
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     design = pam.design_actuator(pam.example("park-singh-active"), [10.0, 20.0],
    ...                                  stroke_limit=1e-4)
    >>> caught[0].category.__name__
    'PlausibilityWarning'
    """


class PartialFileWarning(UserWarning):
    """A file read with ``partial=True`` lost datasets: each is named, with the reason.

    Without ``partial=True`` the same file is an error naming the first dataset lost.

    Examples
    --------
    >>> import os, tempfile, warnings
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> text = open(rig.sample_campaign()["uff"]).read()
    >>> path = os.path.join(tempfile.mkdtemp(), "cut.uff")
    >>> _ = open(path, "w").write(text[:len(text) // 2])
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     data = rig.read_uff(path, partial=True)
    >>> caught[0].category.__name__
    'PartialFileWarning'
    """
