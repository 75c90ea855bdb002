"""Writing command output to a file or stdout, with a clear error instead of a traceback."""

from __future__ import annotations

from pathlib import Path

from ..codes import E504
from ..errors import Diagnostic, Location, ScriptError
from ._console import Console


def write_output(data: bytes, output: str | None, console: Console) -> None:
    """Write ``data`` to the file ``output``, or as UTF-8 text to stdout when it is ``None``."""
    if output is None:
        console.out.write(data.decode("utf-8"))
        return
    write_file(Path(output), data)


def write_file(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path``; a :class:`ScriptError` naming the file when that fails."""
    try:
        path.write_bytes(data)
    except OSError as exc:
        raise ScriptError([Diagnostic(E504, f"cannot write {path}: {exc.strerror or exc}",
                                      Location(str(path)),
                                      hint="check that the directory exists and is writable")]
                          ) from exc
