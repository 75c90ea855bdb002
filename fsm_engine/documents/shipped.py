"""The one lookup for files shipped with fsm-engine: schemas, machines, scenarios, arenas, robots.

In a wheel, ``schemas/`` and ``machines/`` are force-included under ``fsm_engine/_data/``; in a
checkout they sit next to the package directory. Arenas and robots are package data of
``fsm_engine.sim``. :func:`shipped_file` finds each wherever it is; nothing else in the package
uses importlib.resources. Imports nothing from the package.
"""

from __future__ import annotations

import importlib.resources
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    from importlib.resources.abc import Traversable
else:  # importlib.abc.Traversable is deprecated from 3.12 on, so only where it is the only one
    from importlib.abc import Traversable

__all__ = ["Traversable", "shipped_file", "shipped_names"]

_CHECKOUT_ROOT = Path(__file__).resolve().parents[2]

# Folders that are package data of a subpackage: where they are in the installed package, and
# below the checkout root. Anything else is force-included under ``fsm_engine/_data/``.
_PLACES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "arenas": (("sim", "arenas"), ("fsm_engine", "sim", "arenas")),
    "robots": (("sim", "robots"), ("fsm_engine", "sim", "robots")),
}


def _folders(top: str) -> list[Traversable | Path]:
    """Where the shipped folder ``top`` may be (``""``: the data root itself)."""
    parts = (top,) if top else ()
    packaged_parts, checkout_parts = _PLACES.get(top, (("_data", *parts), parts))
    found: list[Traversable | Path] = []
    try:
        packaged: Traversable = importlib.resources.files("fsm_engine")
        for part in packaged_parts:
            packaged = packaged.joinpath(part)
        if packaged.is_dir():
            found.append(packaged)
    except (ModuleNotFoundError, TypeError, OSError):  # namespace or zip quirks: use the checkout
        pass
    local = _CHECKOUT_ROOT.joinpath(*checkout_parts)
    if local.is_dir():
        found.append(local)
    return found


def shipped_file(relative: str) -> Traversable | Path:
    """A file shipped with fsm-engine, e.g. ``shipped_file("machines/obstacle_avoider.yaml")``
    or ``shipped_file("arenas/clutter.yaml")``.

    Args:
        relative: path below the data root, with ``/`` separators: ``schemas/...``,
            ``machines/...``, ``arenas/...``, ``robots/...``, or a file at the top.

    Raises:
        FileNotFoundError: fsm-engine ships no such file.
    """
    top, _, rest = relative.partition("/")
    if not rest:  # a file at the top, like ".pre-commit-hooks.yaml"
        top, rest = "", relative
    for folder in _folders(top):
        candidate = folder
        for part in rest.split("/"):
            candidate = candidate.joinpath(part)
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"fsm-engine ships no file {relative!r}; is the installation complete?")


def shipped_names(folder: str, suffix: str = ".yaml") -> tuple[str, ...]:
    """The names (without ``suffix``) of the files shipped in ``folder``, sorted."""
    names: set[str] = set()
    for place in _folders(folder):
        names.update(p.name.removesuffix(suffix) for p in place.iterdir()
                     if p.name.endswith(suffix) and p.is_file())
    return tuple(sorted(names))
