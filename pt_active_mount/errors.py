"""Exceptions raised for invalid models and system files.

Every message names the parameter, the value it was given and the rule it
breaks, so that a user can fix the input without reading the source.
"""

__all__ = ["ModelError", "ModelTypeError", "SystemFileError"]


class ModelError(ValueError):
    """A model parameter has a value that breaks a rule of the physics or the format."""


class ModelTypeError(TypeError):
    """A model parameter has the wrong type (for example a string where a mount is expected)."""


class SystemFileError(ModelError):
    """A system file (TOML) cannot be read: bad syntax, unknown or missing keys, wrong units."""
