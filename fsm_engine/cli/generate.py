"""``fsm-engine generate FILE --lang c|python -o DIR``: the machine as code, or ``--check`` it.

``--check`` writes nothing: each generated file in DIR must equal what would be generated now,
byte for byte; a stale one is named with why (the machine file changed, another generator
version, or edited by hand), like ``docs --check``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ._console import EXIT_FOUND, EXIT_OK, Console

if TYPE_CHECKING:
    from pathlib import Path

    from ..generate import GeneratedFile

LANGUAGES = ("c", "python")
_DIFF_LINES = 20


def register(subparsers: Any) -> None:
    """Add the ``generate`` subcommand."""
    parser = subparsers.add_parser(
        "generate", help="generate C or standalone Python code for a machine (or --check it)",
        description="Write the machine as code that behaves exactly like `fsm-engine run`: "
        "--lang c writes DIR/NAME.h and DIR/NAME.c (C99, no heap), --lang python writes "
        "DIR/NAME.py (standard library only, MicroPython too). With --check, write nothing and "
        "exit 1 if a file in DIR is missing or differs from what would be generated.")
    parser.add_argument("file", metavar="FILE", help="machine YAML file")
    parser.add_argument("--lang", required=True, choices=LANGUAGES,
                        help="target language")
    parser.add_argument("-o", "--output", metavar="DIR", default=".",
                        help="directory for the generated files (default: the current one)")
    parser.add_argument("--name", metavar="NAME",
                        help="file name and identifier prefix (default: the machine's name)")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in DIR instead of writing them")
    parser.set_defaults(handler=handle)


def generated_files(file: str, lang: str, name: str | None = None) -> Sequence[GeneratedFile]:
    """What ``generate FILE --lang LANG`` writes: the machine file loaded and generated."""
    from pathlib import Path

    from ..generate import generate_c, generate_python
    from ..loader import load_machine
    from ..trace import file_sha256

    generator = generate_c if lang == "c" else generate_python
    return generator(load_machine(file), name=name, machine_file=Path(file).name,
                     sha256=file_sha256(file))


def handle(args: argparse.Namespace, console: Console) -> int:
    """Generate the files, or check them."""
    from pathlib import Path

    from ..codes import E504
    from ..errors import Diagnostic, Location, ScriptError
    from ..output import refuse_input, write_output_file

    files = generated_files(args.file, args.lang, args.name)
    out = Path(args.output)
    if args.check:
        return _check(files, out, args, console)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ScriptError([Diagnostic(E504, f"cannot create {out}: {exc.strerror or exc}",
                                      Location(str(out)), hint="choose another -o DIR")]) from exc
    for generated in files:
        path = out / generated.name
        data = generated.text.encode("utf-8")
        if path.is_file() and path.read_bytes() == data:
            continue
        refuse_input(path, [args.file])
        write_output_file(path, data)
        console.out.write(f"wrote {path.as_posix()}\n")
    return EXIT_OK


def _check(files: Sequence[GeneratedFile], out: Path, args: argparse.Namespace,
           console: Console) -> int:
    stale = [problem for generated in files
             if (problem := _check_file(out / generated.name, generated.text)) is not None]
    for problem in stale:
        console.out.write(problem + "\n")
    if stale:
        options = f" --name {args.name}" if args.name else ""
        console.err.write(f"fsm-engine: {len(stale)} generated file(s) out of date; regenerate "
                          f"them with `fsm-engine generate {args.file} --lang {args.lang}"
                          f"{options} -o {out.as_posix()}` and commit the result\n")
        return EXIT_FOUND
    console.out.write(f"{len(files)} generated file(s) in {out.as_posix()} are up to date\n")
    return EXIT_OK


def _check_file(path: Path, expected: str) -> str | None:
    import difflib

    from ..generate import read_provenance

    if not path.is_file():
        return f"{path.as_posix()}: missing"
    actual = path.read_text("utf-8", "replace")
    if actual == expected:
        return None
    was, now = read_provenance(actual), read_provenance(expected)
    if was is None or now is None:
        reason = "has no provenance header: not a generated file, or edited by hand"
    elif was.sha256 != now.sha256:
        reason = (f"generated from another version of {now.machine_file} "
                  f"(sha256 {was.sha256[:12]}, now {now.sha256[:12]})")
    elif was.generator != now.generator:
        reason = f"generated by {was.generator}, now {now.generator}"
    else:
        reason = "differs from the generated code (edited by hand?)"
    diff = list(difflib.unified_diff(actual.splitlines(), expected.splitlines(),
                                     f"{path.as_posix()} (committed)", "(generated)", lineterm=""))
    shown = "\n".join(diff[:_DIFF_LINES]) + ("\n..." if len(diff) > _DIFF_LINES else "")
    return f"{path.as_posix()}: {reason}\n{shown}"
