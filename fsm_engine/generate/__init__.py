"""Code generation: a machine as C99 (``NAME.h``/``NAME.c``) or as one standalone Python module.

The generated code behaves exactly like the interpreter (docs/semantics.md); the tests prove it
by running both on the same inputs and draws and comparing traces byte for byte. Imports the
model, the guard AST and errors; never the interpreter, the loader or the CLI.
"""

from .c import generate_c
from .mangle import mangle_c, mangle_python, mangle_value
from .plan import GeneratedFile
from .provenance import Provenance, read_provenance
from .python import generate_python

__all__ = [
    "GeneratedFile",
    "Provenance",
    "generate_c",
    "generate_python",
    "mangle_c",
    "mangle_python",
    "mangle_value",
    "read_provenance",
]
