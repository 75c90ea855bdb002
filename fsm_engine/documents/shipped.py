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

# Top folder → where it lives in the installed package, and below the checkout root.
_PLACES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "schemas": (("_data", "schemas"), ("schemas",)),
    "machines": (("_data", "machines"), ("machines",)),
    "arenas": (("sim", "arenas"), ("fsm_engine", "sim", "arenas")),
    "robots": (("sim", "robots"), ("fsm_engine", "sim", "robots")),
}


def _folders(top: str) -> list[Traversable | Path]:
    if top not in _PLACES:
        raise FileNotFoundError(f"fsm-engine ships no folder {top!r}")
    packaged_parts, checkout_parts = _PLACES[top]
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
        relative: path below the data root, with ``/`` separators; the first part is one of
            ``schemas``, ``machines``, ``arenas``, ``robots``.

    Raises:
        FileNotFoundError: fsm-engine ships no such file.
    """
    top, _, rest = relative.partition("/")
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
