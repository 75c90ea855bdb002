"""``fsm-engine docs FILE... -o DIR``: write one docs page (+ SVG) per machine, or ``--check``.

``--check`` needs no Graphviz: a page must equal what would be generated, byte for byte, and
its SVG must carry the stamp of the current DOT source (layout coordinates differ between
Graphviz versions and installed fonts, so they are not compared). Each page lists the findings
of :func:`fsm_engine.analysis.analyse`, as ``fsm-engine check`` reports them.
"""

from __future__ import annotations

import argparse
import difflib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..analysis import analyse
from ..codes import E505
from ..errors import Diagnostic, Location, ScriptError
from ..export.page import GENERATED_MARK, MachinePage, build_page, render_index
from ..export.render import render_with_dot, source_stamp, svg_stamp
from ..loader import load_machine
from ..model import Machine
from ._console import EXIT_FOUND, EXIT_OK, Console
from ._files import write_file

INDEX = "index.md"
_DIFF_LINES = 20


def register(subparsers: Any) -> None:
    """Add the ``docs`` subcommand."""
    parser = subparsers.add_parser(
        "docs", help="generate (or --check) the machines' documentation pages",
        description="Write DIR/<name>.md and DIR/<name>.svg for each machine FILE, and "
        "DIR/index.md linking them. With --check, write nothing and exit 1 if any of "
        "those files is missing or differs from what would be generated.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("-o", "--output", metavar="DIR", default="docs/machines",
                        help="directory for the pages (default: docs/machines)")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in DIR instead of writing them")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Generate the pages, or check them."""
    pages = _pages(args.files)
    out = Path(args.output)
    if args.check:
        return _check(pages, out, console)
    out.mkdir(parents=True, exist_ok=True)
    for page in pages:
        svg = render_with_dot(page.dot, "svg")
        _write_if_changed(out / page.page_name, page.markdown.encode("utf-8"), console)
        _write_if_changed(out / page.svg_name, svg, console)
    _write_if_changed(out / INDEX, render_index(pages).encode("utf-8"), console)
    return EXIT_OK


def _pages(files: Sequence[str]) -> list[MachinePage]:
    pages: dict[str, MachinePage] = {}
    for file in files:
        path = Path(file)
        slug = path.stem
        if slug in pages or slug == Path(INDEX).stem:
            raise ScriptError([Diagnostic(
                E505, f"two machines would share the page {slug}.md", Location(file),
                hint="give each machine file a different name")])
        machine = load_machine(file)
        pages[slug] = build_page(machine, slug, _display_path(path), findings_for(machine))
    return list(pages.values())


def _display_path(path: Path) -> str:
    # No absolute paths in generated pages: relative to the working directory when possible.
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.name


def findings_for(machine: Machine) -> list[Diagnostic]:
    """The findings of ``fsm-engine check`` (RNG enabled) for ``machine``, as diagnostics."""
    return [Diagnostic(f.code, f.message, f.location, f.severity)
            for f in analyse(machine).findings]


def _write_if_changed(path: Path, data: bytes, console: Console) -> None:
    if path.exists() and path.read_bytes() == data:
        return
    write_file(path, data)
    console.out.write(f"wrote {path.as_posix()}\n")


def _check(pages: Sequence[MachinePage], out: Path, console: Console) -> int:
    stale = [problem for page in pages for problem in _check_page(page, out)]
    stale += _check_text(out / INDEX, render_index(pages))
    expected = {page.page_name for page in pages} | {INDEX}
    stale += [f"{path.as_posix()}: a generated page whose machine was not given"
              for path in sorted(out.glob("*.md"))
              if path.name not in expected and _is_generated(path)]
    for problem in stale:
        console.out.write(problem + "\n")
    if stale:
        console.err.write(f"fsm-engine: {len(stale)} docs file(s) out of date; regenerate them "
                          f"with `fsm-engine docs FILE... -o {out.as_posix()}` (without --check) "
                          "and commit the result\n")
        return EXIT_FOUND
    console.out.write(f"{len(pages)} machine page(s) in {out.as_posix()} are up to date\n")
    return EXIT_OK


def _check_page(page: MachinePage, out: Path) -> list[str]:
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
    return path.read_text("utf-8", "replace").startswith(GENERATED_MARK)
