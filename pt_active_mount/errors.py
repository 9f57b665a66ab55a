"""Exceptions raised for invalid models and system files.

Every message names the parameter, the value it was given and the rule it
breaks, so that a user can fix the input without reading the source.
"""

__all__ = ["ModelError", "ModelTypeError", "SystemFileError", "OutputError"]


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
    ...     pam.Rubber("stiff")
    ... except pam.ModelTypeError as error:
    ...     print(error)
    k = 'stiff': must be a real number, not str
    """


class SystemFileError(ModelError):
    """A system file (TOML) cannot be read: bad syntax, unknown or missing keys, wrong units.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.loads('format = 1')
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
    ...     pam.save(pam.example("park-singh-passive"), "/no/such/folder/system.toml")
    ... except pam.OutputError as error:
    ...     print(error)
    path = '/no/such/folder/system.toml': the folder '/no/such/folder' does not exist
    """
