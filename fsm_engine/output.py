"""Writing output files: never over one of the command's own inputs, never half a file.

Every file a command writes (diagrams, pictures, docs pages, witness scripts) goes through
:func:`write_output_file`: the data goes to a temporary file beside the target, which then
replaces the target in one rename, so a failed write (a full disk, a killed process) leaves the
old file or none — never half of one. A trace is the exception: it is appended and flushed line
by line (:mod:`fsm_engine.trace`), so that a SIGKILL loses at most its last line; it is checked
with :func:`refuse_input` like every other output before it is opened.

Imports only :mod:`fsm_engine.errors`; never the CLI.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

from .codes import E504, E540
from .errors import Diagnostic, Location, ScriptError

__all__ = ["OutputError", "refuse_input", "write_output_file"]

PathLike = str | os.PathLike[str]


class OutputError(ScriptError):
    """An output file cannot be written (E504), or would overwrite an input (E540)."""


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):  # either does not exist (or a name the OS refuses)
        return False


def refuse_input(target: PathLike, inputs: Iterable[PathLike | None],
                 what: str = "output") -> None:
    """Raise if ``target`` is one of ``inputs`` (the same file, by any name or link).

    Args:
        target: the file about to be written.
        inputs: the files the command reads; ``None`` entries (options not given) are skipped.
        what: how the message names the target (``"trace"``, ``"picture"`` …).

    Raises:
        OutputError: E540, naming the input that would be lost.
    """
    path = Path(target)
    for source in inputs:
        if source is not None and _same_file(path, Path(source)):
            raise OutputError([Diagnostic(
                E540, f"refusing to write the {what} over the input file {os.fspath(source)}",
                Location(os.fspath(target)), hint="choose another file name for the output")])


def _is_special(path: Path) -> bool:
    # A device or FIFO (/dev/stdout, /dev/null) is written in place: it cannot be renamed over.
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


def write_output_file(path: PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` whole or not at all (temporary file beside it, then rename).

    Raises:
        OutputError: E504 naming the file when it cannot be written (no such directory, a
            directory in the way, a full disk, no permission).
    """
    target = Path(path)
    try:
        if _is_special(target):
            with open(target, "wb") as handle:
                handle.write(data)
            return
        if target.is_dir():
            raise IsADirectoryError(21, "Is a directory")
        _replace(target, data)
    except OSError as exc:
        raise OutputError([Diagnostic(
            E504, f"cannot write {os.fspath(path)}: {exc.strerror or exc}",
            Location(os.fspath(path)),
            hint="check that the directory exists and is writable, and the disk is not full")]
        ) from exc


def _replace(target: Path, data: bytes) -> None:
    fd, temporary = tempfile.mkstemp(prefix=f".{target.name[:64]}.", suffix=".tmp",
                                     dir=target.parent if str(target.parent) else ".")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        with contextlib.suppress(OSError):
            # Keep an existing file's permissions; a new one gets the usual umask-based mode.
            os.chmod(temporary, target.stat().st_mode & 0o7777 if target.exists()
                     else 0o666 & ~_umask())
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current
