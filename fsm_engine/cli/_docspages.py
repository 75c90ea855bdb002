"""The work of ``fsm-engine docs``: build each page, then write the changed files or --check.

Imported by :func:`fsm_engine.cli.docs.handle` only, when the command runs.
"""

from __future__ import annotations

import argparse
import difflib
import html
import re
import shlex
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ..codes import E504, E505
from ._console import EXIT_FOUND, EXIT_OK, Console

if TYPE_CHECKING:
    from ..errors import Diagnostic
    from ..export.page import MachinePage
    from ..model import Machine

INDEX = "index.md"
_DIFF_LINES = 20


def regenerate_command(files: Sequence[str], out: Path) -> str | None:
    """The ``fsm-engine docs`` command (without ``--check``) that writes these pages, with the
    paths as given relative to the working directory; ``None`` if one is outside it (pages
    carry no absolute paths, so they then say only to regenerate them)."""
    shown = [_relative(Path(f)) for f in files] + [_relative(out)]
    if None in shown:
        return None
    *pages, directory = (shlex.quote(p) for p in shown if p is not None)
    return " ".join(["fsm-engine docs", *pages, "-o", directory])


def _relative(path: Path) -> str | None:
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return None


def generate(args: argparse.Namespace, console: Console) -> int:
    """Generate the pages, or check them; the exit status."""
    from ..export.page import render_index
    from ..export.render import render_with_dot

    out = Path(args.output)
    command = regenerate_command(args.files, out)
    pages = _pages(args.files, command, out)
    if args.check:
        return _check(pages, out, command, console)
    _make_directory(out)
    inputs = list(args.files)
    for page in pages:
        svg = render_with_dot(page.dot, "svg")
        _write_if_changed(out / page.page_name, page.markdown.encode("utf-8"), inputs, console)
        _write_if_changed(out / page.svg_name, svg, inputs, console)
    _write_if_changed(out / INDEX, render_index(pages, command).encode("utf-8"), inputs,
                      console)
    return EXIT_OK


def _make_directory(out: Path) -> None:
    from ..errors import Diagnostic, Location, ScriptError

    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:  # a file of that name (FileExistsError), no permission, ...
        reason = "it is a file, not a directory" if out.exists() else exc.strerror or str(exc)
        raise ScriptError([Diagnostic(
            E504, f"cannot write the pages to {out.as_posix()}: {reason}",
            Location(out.as_posix()), hint="-o names the directory for the pages")]) from exc


def _pages(files: Sequence[str], command: str | None, out: Path) -> list[MachinePage]:
    from ..errors import Diagnostic, Location, ScriptError
    from ..export.page import build_page
    from ..loader import load_machine

    pages: dict[str, MachinePage] = {}
    for file in files:
        path = Path(file)
        slug = path.stem
        if slug in pages or slug == Path(INDEX).stem:
            raise ScriptError([Diagnostic(
                E505, f"two machines would share the page {slug}.md", Location(file),
                hint="give each machine file a different name")])
        machine = load_machine(file)
        pages[slug] = build_page(machine, slug, _display_path(path), findings_for(machine),
                                 command=command, simulation=_simulation_title(out, slug))
    return list(pages.values())


_TITLE = re.compile(r"<title>(.*?)</title>", re.DOTALL)


def _simulation_title(out: Path, slug: str) -> str | None:
    """The title of the simulation picture beside the page (what ``fsm-engine simulate``
    wrote: its first ``<title>``), or ``None`` when there is no picture."""
    from ..export.page import simulation_name

    path = out / simulation_name(slug)
    if not path.is_file():
        return None
    found = _TITLE.search(path.read_text("utf-8", "replace"))
    return " ".join(html.unescape(found.group(1)).split()) if found else f"{slug} simulated"


def _display_path(path: Path) -> str:
    # No absolute paths in generated pages: relative to the working directory when possible.
    relative = _relative(path)
    return path.name if relative is None else relative


def findings_for(machine: Machine) -> list[Diagnostic]:
    """The findings of ``fsm-engine check`` (RNG enabled) for ``machine``, as diagnostics."""
    from ..analysis import analyse
    from ..errors import Diagnostic

    return [Diagnostic(f.code, f.message, f.location, f.severity)
            for f in analyse(machine).findings]


def _write_if_changed(path: Path, data: bytes, inputs: list[str], console: Console) -> None:
    from ..output import refuse_input, write_output_file

    if path.is_file() and path.read_bytes() == data:
        return
    refuse_input(path, inputs, "page")
    write_output_file(path, data)
    console.info(f"wrote {path.as_posix()}")


def _check(pages: Sequence[MachinePage], out: Path, command: str | None,
           console: Console) -> int:
    from ..export.page import render_index

    stale = [problem for page in pages for problem in _check_page(page, out)]
    stale += _check_text(out / INDEX, render_index(pages, command))
    expected = {page.page_name for page in pages} | {INDEX}
    stale += [f"{path.as_posix()}: a generated page whose machine was not given"
              for path in sorted(out.glob("*.md"))
              if path.name not in expected and _is_generated(path)]
    for problem in stale:
        console.out.write(problem + "\n")
    if stale:
        console.err.write(f"fsm-engine: {len(stale)} docs file(s) out of date; regenerate them "
                          f"with `{command or 'fsm-engine docs FILE... -o DIR'}` and commit "
                          "the result\n")
        return EXIT_FOUND
    console.info(f"{len(pages)} machine page(s) in {out.as_posix()} are up to date")
    return EXIT_OK


def _check_page(page: MachinePage, out: Path) -> list[str]:
    from ..export.render import source_stamp, svg_stamp

    problems = _check_text(out / page.page_name, page.markdown)
    svg_path = out / page.svg_name
    if not svg_path.exists():
        problems.append(f"{svg_path.as_posix()}: missing")
    elif svg_stamp(svg_path.read_text("utf-8", "replace")) != source_stamp(page.dot):
        problems.append(f"{svg_path.as_posix()}: drawn from a different version of the machine")
    return problems


def _check_text(path: Path, expected: str) -> list[str]:
    if not path.exists():
        return [f"{path.as_posix()}: missing"]
    actual = path.read_text("utf-8", "replace")
    if actual == expected:
        return []
    diff = list(difflib.unified_diff(actual.splitlines(), expected.splitlines(),
                                     f"{path.as_posix()} (committed)", "(generated)", lineterm=""))
    shown = "\n".join(diff[:_DIFF_LINES]) + ("\n..." if len(diff) > _DIFF_LINES else "")
    return [f"{path.as_posix()}: differs from the generated page\n{shown}"]


def _is_generated(path: Path) -> bool:
    from ..export.page import GENERATED_MARK

    return path.read_text("utf-8", "replace").startswith(GENERATED_MARK)
