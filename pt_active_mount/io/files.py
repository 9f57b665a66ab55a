"""Reading input files with clear errors, and writing results safely: atomically, or not at all.

A temporary file is written in the target's folder and renamed over the
target only when it is complete, so an interrupted or failed write never
leaves a truncated file, and what was there before stays as it was.
"""

from __future__ import annotations

import codecs
import os
import pathlib
import tempfile

from ..errors import ModelError, ModelTypeError, OutputError, SystemFileError

__all__ = ["write_atomic", "output_path", "read_text"]


def one_line(text: str) -> str:
    """``text`` as one line of a written file: control characters and line breaks become
    spaces, runs of white space one space (a name in a comment can never start a card).

    Shared by the CAE writers; not part of the user API (not in ``__all__``).

    Examples
    --------
    >>> one_line("engine\\nGRID 1")
    'engine GRID 1'
    """
    return " ".join("".join(ch if ch.isprintable() else " " for ch in text).split())


#: What ``encoding="auto"`` tries, in order, after a byte-order mark (UTF-8 or UTF-16).
AUTO_ENCODINGS = ("utf-8", "cp1252")


def decode_text(data: bytes, source: str, encoding: str = "utf-8") -> str:
    """``data`` as text: UTF-8 (a byte-order mark dropped), a named codec, or ``"auto"``.

    ``"auto"`` follows a byte-order mark (UTF-8 or UTF-16), else tries UTF-8,
    then cp1252 (Excel's default export in Western Europe).  A failure names
    ``source``, the first bad byte and what to pass.

    Examples
    --------
    >>> decode_text("Dämpfung".encode("cp1252"), "rig.csv", "auto")
    'Dämpfung'
    """
    if not isinstance(encoding, str):
        raise ModelTypeError(f"encoding = {encoding!r}: must be a codec name or 'auto'")
    if encoding != "auto":
        try:
            codecs.lookup(encoding)
        except LookupError:
            raise ModelError(f"encoding = {encoding!r}: unknown; give e.g. 'utf-8', "
                             "'utf-8-sig', 'utf-16', 'cp1252' or 'auto'") from None
    if encoding == "auto":
        if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
            tries = ("utf-16",)
        elif data.startswith(codecs.BOM_UTF8):
            tries = ("utf-8-sig",)
        else:
            tries = AUTO_ENCODINGS
    else:
        tries = ("utf-8-sig",) if encoding.lower().replace("_", "-") in ("utf-8", "utf8") \
            else (encoding,)
    for codec in tries:
        try:
            return data.decode(codec)
        except UnicodeDecodeError as error:
            last = error
    where = f"byte {last.start} (0x{data[last.start]:02x})"
    names = " or ".join("UTF-8" if c in ("utf-8", "utf-8-sig") else c for c in tries)
    advice = "; pass the file's encoding (encoding= or --encoding, e.g. 'cp1252', 'utf-16')" \
        if encoding != "utf-8" else ""
    raise SystemFileError(f"{source}: not {names} text ({where}){advice}")


def read_text(path, kind: str = "file", encoding: str = "utf-8") -> str:
    """The text of ``path`` (UTF-8 unless told, a byte-order mark dropped), or one clear error.

    Parameters
    ----------
    path : str or os.PathLike
    kind : str
        What the file should be, for the messages (``"system file"``, ...).
    encoding : str
        A codec name, or ``"auto"`` (a byte-order mark, else UTF-8, else cp1252).

    Raises
    ------
    ModelTypeError
        ``path`` is not a path.
    SystemFileError
        The file is missing, a folder, unreadable or not text in that encoding.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     read_text("/no/such/cases.toml", "load-case file")
    ... except pam.SystemFileError as error:
    ...     print(error)
    /no/such/cases.toml: cannot be read (No such file or directory)
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)) or path == "":
        raise ModelTypeError(f"path = {path!r}: must be a file path (str or os.PathLike)")
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except IsADirectoryError:
        raise SystemFileError(f"{os.fspath(path)}: is a folder, not a {kind}") from None
    except OSError as error:
        raise SystemFileError(f"{os.fspath(path)}: cannot be read ({error.strerror})") from None
    return decode_text(data, os.fspath(path), encoding)


def output_path(path, name: str = "path") -> pathlib.Path:
    """``path`` as a `pathlib.Path` to write to: a string or path-like, its folder existing.

    Parameters
    ----------
    path : str or os.PathLike
    name : str
        The parameter's name, for the message.

    Examples
    --------
    >>> from pt_active_mount.io.files import output_path
    >>> output_path("report.md").name
    'report.md'
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)) or path == "":
        raise ModelTypeError(f"{name} = {path!r}: must be a file path (str or os.PathLike)")
    path = pathlib.Path(path)
    folder = path.parent
    try:
        is_folder, folder_exists = path.is_dir(), folder.is_dir()
    except OSError as error:  # a name too long for the file system, a path it cannot look at
        raise OutputError(f"{name} = {str(path)!r:.120}: cannot be written "
                          f"({error.strerror or error})") from None
    if is_folder:
        raise OutputError(f"{name} = {str(path)!r}: is a folder, not a file")
    if not folder_exists:
        raise OutputError(f"{name} = {str(path)!r}: the folder {str(folder)!r} does not exist")
    return path


def write_atomic(path, data, name: str = "path") -> pathlib.Path:
    """Write ``data`` (str as UTF-8, or bytes) to ``path`` atomically; return the path.

    Parameters
    ----------
    path : str or os.PathLike
    data : str or bytes
    name : str
        The parameter's name, for the message.

    Raises
    ------
    OutputError
        The file cannot be written; nothing was changed.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from pt_active_mount.io.files import write_atomic
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "note.txt"
    >>> write_atomic(target, "kept whole").read_text()
    'kept whole'
    """
    path = output_path(path, name)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    temporary = None
    try:
        # a long name, a read-only folder: refused here as below, with nothing left behind
        handle, temporary = tempfile.mkstemp(prefix=f".{path.name[:200]}.", suffix=".tmp",
                                             dir=path.parent)
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        if path.exists():
            os.chmod(temporary, path.stat().st_mode & 0o777)
        else:
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(temporary, 0o666 & ~mask)
        os.replace(temporary, path)
    except OSError as error:
        try:
            if temporary is not None:
                os.unlink(temporary)
        except OSError:
            pass
        raise OutputError(f"{name} = {str(path)!r:.200}: cannot be written "
                          f"({error.strerror or error})") from None
    return path
