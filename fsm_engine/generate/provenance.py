"""The provenance header of generated files, and reading it back for ``generate --check``.

Every generated file starts with the same three facts, in the target's comment syntax: the
machine file's name, the SHA-256 of its bytes, and the generator (fsm-engine) version. Imports
nothing from fsm_engine.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Provenance", "read_provenance"]

_FIELD = re.compile(r"^\W*(machine file|machine sha256|generator): (.*?)\s*$", re.MULTILINE)


@dataclass(frozen=True, slots=True)
class Provenance:
    """Where a generated file comes from.

    Attributes:
        machine_file: the machine file's name (no directory: the header must not depend on
            where the generator ran).
        sha256: hex SHA-256 of the machine file's bytes, or ``"unknown"`` (machine from text).
        generator: ``fsm-engine <version> generate --lang <lang>``.
    """

    machine_file: str
    sha256: str
    generator: str

    def lines(self) -> tuple[str, ...]:
        """The header lines, without comment markers."""
        return (
            f"machine file: {self.machine_file}",
            f"machine sha256: {self.sha256}",
            f"generator: {self.generator}",
            "Do not edit: change the machine file and generate again.",
        )


def read_provenance(text: str) -> Provenance | None:
    """The provenance in the first lines of a generated file, or ``None`` if it has none."""
    fields = {match[1]: match[2] for match in _FIELD.finditer("\n".join(text.splitlines()[:12]))}
    if len(fields) != 3:
        return None
    return Provenance(fields["machine file"], fields["machine sha256"], fields["generator"])
