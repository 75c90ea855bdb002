"""The packaged JSON Schema of the machine format, and the other files shipped with the package.

In a wheel, hatchling's force-include puts ``schemas/`` and ``machines/`` under
``fsm_engine/_data/``; in a checkout they sit next to the package directory. Both are found the
same way by :func:`shipped_file`.

Imports nothing from the package; never the loader, the interpreter, the cli or the exporters.
"""

from __future__ import annotations

import functools
import importlib.resources
import json
import sys
from pathlib import Path
from typing import Any

from jsonschema import Draft202012Validator, validators

if sys.version_info >= (3, 11):
    from importlib.resources.abc import Traversable
else:  # importlib.abc.Traversable is deprecated from 3.12 on, so only where it is the only one
    from importlib.abc import Traversable

__all__ = ["SCHEMA_FILE", "load_schema", "schema_validator", "shipped_file"]

SCHEMA_FILE = "schemas/machine.schema.json"
"""Where the machine schema is, relative to the shipped data root."""

_CHECKOUT_ROOT = Path(__file__).resolve().parent.parent


def shipped_file(relative: str) -> Traversable | Path:
    """A file shipped with fsm-engine, e.g. ``shipped_file("machines/obstacle_avoider.yaml")``.

    Looks in the installed package data first, then in the source checkout.

    Args:
        relative: path below the data root, with ``/`` separators.

    Raises:
        FileNotFoundError: the file is in neither place.
    """
    try:
        packaged: Traversable = importlib.resources.files("fsm_engine").joinpath("_data")
        for part in relative.split("/"):
            packaged = packaged.joinpath(part)
        if packaged.is_file():
            return packaged
    except (ModuleNotFoundError, TypeError, OSError):  # namespace or zip quirks: use the checkout
        pass
    local = _CHECKOUT_ROOT.joinpath(*relative.split("/"))
    if local.is_file():
        return local
    raise FileNotFoundError(f"fsm-engine ships no file {relative!r}; is the installation complete?")


@functools.cache
def load_schema(name: str = "machine") -> dict[str, Any]:
    """The shipped JSON Schema ``schemas/<name>.schema.json`` (draft 2020-12), parsed once:
    ``machine``, ``wiring``, ``arena`` or ``robot``. Do not mutate the result."""
    text = shipped_file(f"schemas/{name}.schema.json").read_text(encoding="utf-8")
    loaded: dict[str, Any] = json.loads(text)
    return loaded


def _is_integer(checker: object, instance: object) -> bool:
    # JSON Schema counts 5.0 as an integer; a YAML file that writes 5.0 means a float, and
    # `rays: 5.0` or `raw: 0.0` must not pass as 5 or 0. Booleans are not integers either.
    return isinstance(instance, int) and not isinstance(instance, bool)


_StrictValidator = validators.extend(  # type: ignore[no-untyped-call]  # jsonschema's stubs
    Draft202012Validator,
    type_checker=Draft202012Validator.TYPE_CHECKER.redefine("integer", _is_integer),
)


@functools.cache
def schema_validator(name: str = "machine") -> Draft202012Validator:
    """A validator for the shipped schema ``name`` (see :func:`load_schema`), built once.

    Its ``integer`` is a whole number written without a decimal point: ``5.0`` is refused."""
    validator: Draft202012Validator = _StrictValidator(load_schema(name))
    return validator
