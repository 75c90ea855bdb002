"""The work of ``fsm-engine init``: the starter files, then ``git init``.

Imported by :func:`fsm_engine.cli.init.handle` only, when the command runs.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import yaml

from ..codes import E504, E506
from ..documents import shipped_file
from ..errors import Diagnostic, Location, ScriptError
from ..output import write_output_file
from ._console import EXIT_OK, Console
from ._files import schema_bytes

SCHEMA_PATH = "schemas/machine.schema.json"
MACHINE_GLOBS = ("*.fsm.yaml", "machines/*.yaml")


def _shipped(relative: str) -> Callable[[], bytes]:
    return lambda: shipped_file(relative).read_bytes()


def _vscode_settings() -> bytes:
    # Keys of yaml.schemas are relative to the workspace folder: the schema written beside it.
    settings = {"yaml.schemas": {f"./{SCHEMA_PATH}": list(MACHINE_GLOBS)}}
    return (json.dumps(settings, indent=2) + "\n").encode("utf-8")


def _pre_commit_config() -> bytes:
    # The published hooks install fsm-engine from its repository; locally they run the
    # fsm-engine this project already has (pip install robot-fsm-engine), offline.
    hooks = yaml.safe_load(shipped_file(".pre-commit-hooks.yaml").read_text(encoding="utf-8"))
    local = [{**hook, "language": "system"} for hook in hooks]
    header = ("# pre-commit hooks: `pip install pre-commit`, then `pre-commit install` once.\n"
              "# They run the fsm-engine installed here; docs/hooks.md shows the remote form.\n")
    body = yaml.safe_dump({"repos": [{"repo": "local", "hooks": local}]}, sort_keys=False)
    return (header + body).encode("utf-8")


FILES: dict[str, Callable[[], bytes]] = {
    "machines/obstacle_avoider.yaml": _shipped("machines/obstacle_avoider.yaml"),
    "machines/scenarios/obstacle_avoider.csv": _shipped("machines/scenarios/obstacle_avoider.csv"),
    SCHEMA_PATH: lambda: schema_bytes("machine"),
    ".vscode/settings.json": _vscode_settings,
    ".pre-commit-config.yaml": _pre_commit_config,
}
"""What ``init`` writes, relative to DIR, and how to make each file's contents."""


def _refuse_existing(root: Path) -> None:
    existing = [relative for relative in FILES if (root / relative).exists()]
    if existing:
        raise ScriptError([
            Diagnostic(E506, "the file exists; init never overwrites a file",
                       Location(str(root / relative)),
                       hint="move it away, or run init in an empty directory")
            for relative in existing])


def _inside_work_tree(root: Path, git: str) -> bool:
    probe = subprocess.run(  # noqa: S603 - git from PATH, fixed argument list
        [git, "rev-parse", "--is-inside-work-tree"], cwd=root, capture_output=True, text=True,
        check=False)
    return probe.returncode == 0 and probe.stdout.strip() == "true"


def _git_init(root: Path, console: Console) -> None:
    git = shutil.which("git")
    if git is None:
        console.out.write("git not found: no repository made (pre-commit needs one)\n")
        return
    if _inside_work_tree(root, git):
        return  # the user's own repository: leave its index alone
    for command in ([git, "init", "-q"], [git, "add", "--", *FILES]):
        done = subprocess.run(  # noqa: S603 - git from PATH, our own file names
            command, cwd=root, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            console.error(f"{' '.join(command[1:3])} failed in {root}: {done.stderr.strip()}")
            return
    console.out.write(f"initialised a git repository in {root} and staged the files\n")


def create(args: argparse.Namespace, console: Console) -> int:
    """Write the starter files, refusing to overwrite any; the exit status."""
    root = Path(args.directory)
    _refuse_existing(root)
    for relative, contents in FILES.items():
        target = root / relative
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ScriptError([Diagnostic(E504, f"cannot create {target.parent}: "
                                          f"{exc.strerror or exc}", Location(str(target.parent)),
                                          hint="check that the directory is writable")]) from exc
        write_output_file(target, contents())
        console.info(f"wrote {target}")
    if not args.no_git:
        _git_init(root, console)
    console.out.write(f"next: cd {root} && fsm-engine validate machines/*.yaml && "
                      "fsm-engine run machines/obstacle_avoider.yaml "
                      "--inputs machines/scenarios/obstacle_avoider.csv\n")
    return EXIT_OK
