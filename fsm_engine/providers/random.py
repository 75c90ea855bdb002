"""Random providers: disabled (declared values), fixed, a cycling sequence, a seeded PRNG."""

from __future__ import annotations

import random
from collections.abc import Sequence

from ..codes import E501
from ..errors import Diagnostic, Location, ScriptError
from ..model import Machine, RandomSource, RawValue

__all__ = [
    "DisabledRandom",
    "FixedRandom",
    "SeededRandom",
    "SequenceRandom",
    "random_from_spec",
    "undeclared_values",
]


class DisabledRandom:
    """The RNG disabled: every source takes its declared ``disabled`` value."""

    def draw(self, source: RandomSource) -> RawValue:
        """``source.disabled``."""
        return source.disabled

    def __repr__(self) -> str:
        return "DisabledRandom()"


class FixedRandom:
    """Every source takes ``value`` (which must be in each drawn source's domain)."""

    def __init__(self, value: RawValue) -> None:
        self.value = value

    def draw(self, source: RandomSource) -> RawValue:
        """``value``."""
        return self.value

    def __repr__(self) -> str:
        return f"FixedRandom({self.value!r})"


class SequenceRandom:
    """Draws ``values`` in order, one per draw, starting over after the last."""

    def __init__(self, values: Sequence[RawValue]) -> None:
        if not values:
            raise ValueError("a random sequence needs at least one value")
        self.values = tuple(values)
        self._next = 0

    def draw(self, source: RandomSource) -> RawValue:
        """The next value of the sequence."""
        value = self.values[self._next]
        self._next = (self._next + 1) % len(self.values)
        return value

    def __repr__(self) -> str:
        return f"SequenceRandom({list(self.values)!r})"


class SeededRandom:
    """Uniform choice from each source's values with :class:`random.Random` seeded by ``seed``."""

    def __init__(self, seed: int) -> None:
        self.seed = seed
        # Not for cryptography: reproducible simulation runs are the point.
        self._random = random.Random(seed)  # noqa: S311

    def draw(self, source: RandomSource) -> RawValue:
        """A value of ``source.values``, uniformly."""
        return self._random.choice(source.values)

    def __repr__(self) -> str:
        return f"SeededRandom({self.seed!r})"


def _parse_raw(text: str) -> RawValue:
    stripped = text.strip()
    try:
        return int(stripped)
    except ValueError:
        return stripped


RandomSpecProvider = DisabledRandom | FixedRandom | SequenceRandom | SeededRandom


def random_from_spec(spec: str, *, source: str = "<rng>") -> RandomSpecProvider:
    """Parse ``disabled``, ``fixed:V``, ``sequence:a,b,…`` or ``seed:N`` into a provider.

    ``source`` names where the text came from in an error (the CLI passes its option name).

    Raises:
        ScriptError: the text is none of those forms.
    """
    kind, sep, rest = spec.partition(":")
    kind = kind.strip()
    if kind == "disabled" and not sep:
        return DisabledRandom()
    if kind == "fixed" and rest.strip():
        return FixedRandom(_parse_raw(rest))
    if kind == "sequence" and rest.strip():
        parts = rest.split(",")
        if all(part.strip() for part in parts):
            return SequenceRandom([_parse_raw(part) for part in parts])
    if kind == "seed":
        try:
            return SeededRandom(int(rest.strip()))
        except ValueError:
            pass
    raise ScriptError(
        [
            Diagnostic(
                E501,
                f"cannot read random provider {spec!r}",
                Location(source),
                hint="use disabled, fixed:V, sequence:a,b,... or seed:N",
            )
        ]
    )


_SHOWN_VALUES = 10  # a long domain is cut in messages; the file lists them all


def _values_text(source: RandomSource) -> str:
    shown = ", ".join(str(v) for v in source.values[:_SHOWN_VALUES])
    more = len(source.values) - _SHOWN_VALUES
    return shown + (f", ... ({more} more)" if more > 0 else "")


def undeclared_values(rng: object, machine: Machine) -> str | None:
    """Why ``rng`` would draw a value ``machine`` does not declare, or ``None`` if it cannot.

    Checked before tick 0 so that a bad ``fixed:V`` or ``sequence:…`` fails at once, not at the
    first draw. A fixed value must be a value of every random source (each draws it); a
    sequence value must be a value of at least one (which source draws it depends on the run).
    Other providers choose from the declared values and always pass.
    """
    sources = machine.random_sources
    if isinstance(rng, FixedRandom):
        for source in sources:
            if rng.value not in source.values:
                return (f"{rng.value!r} is not a value of random source {source.name!r} "
                        f"(values: {_values_text(source)})")
    if isinstance(rng, SequenceRandom) and sources:
        for value in rng.values:
            if not any(value in source.values for source in sources):
                names = "; ".join(f"{s.name!r}: {_values_text(s)}" for s in sources)
                return f"{value!r} is not a value of any random source ({names})"
    return None
