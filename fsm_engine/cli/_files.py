"""Command output to a file (through :mod:`fsm_engine.output`) or to stdout."""

from __future__ import annotations

from collections.abc import Iterable

from ._console import Console


def write_output(data: bytes, output: str | None, console: Console,
                 inputs: Iterable[str | None] = ()) -> None:
    """Write ``data`` to the file ``output`` (never over one of ``inputs``), or as UTF-8 text
    to stdout when ``output`` is ``None``."""
    if output is None:
        console.out.write(data.decode("utf-8"))
        return
    from ..output import refuse_input, write_output_file

    refuse_input(output, inputs)
    write_output_file(output, data)


def schema_bytes(kind: str) -> bytes:
    """The packaged ``schemas/<kind>.schema.json``, exactly as shipped (``schema``, ``init``)."""
    from ..documents import shipped_file

    return shipped_file(f"schemas/{kind}.schema.json").read_bytes()
