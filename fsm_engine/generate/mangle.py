"""Names from a machine file turned into identifiers of a target language: one function each.

Every name the loader accepts (any ``str.isidentifier()`` text, unicode included) becomes an
ASCII identifier. Two different names never become the same identifier, and the result never
contains ``__``, nor starts or ends with ``_``, so generators may join two mangled names with
``__`` (an output and one of its values) and stay collision-free:

- a *plain* name (ASCII letters and digits in groups joined by single ``_``, not a keyword or
  a name the target's headers reserve, not starting with ``U_``) is kept as written, case and all;
- any other name becomes ``U_<its letters and digits>_<hex of its UTF-8 bytes>``: the hex part
  alone determines the name, and no plain name starts with ``U_``.

Integer values of random sources (``0``, ``-3``) become ``0``, ``0n3``: names never start with a
digit. Imports nothing from fsm_engine.
"""

from __future__ import annotations

import keyword
import re

__all__ = ["C_RESERVED", "PYTHON_RESERVED", "mangle_c", "mangle_python", "mangle_value"]

_PLAIN = re.compile(r"[A-Za-z0-9]+(?:_[A-Za-z0-9]+)*\Z")
_WORDS = re.compile(r"[A-Za-z0-9]+")
_ESCAPE_MARK = "U_"

_C_WORDS = (
    # C99 keywords, the C11/C23 ones a newer compiler may enforce, and the macros and type names
    # of the headers generated code includes (stdbool.h, stdint.h, string.h, stddef.h).
    "auto break case char const continue default do double else enum extern float for goto if "
    "inline int long register restrict return short signed sizeof static struct switch typedef "
    "union unsigned void volatile while _Bool _Complex _Imaginary alignas alignof bool "
    "constexpr false nullptr static_assert thread_local true typeof typeof_unqual "
    "NULL EOF offsetof size_t ptrdiff_t wchar_t max_align_t errno assert "
    "int8_t int16_t int32_t int64_t uint8_t uint16_t uint32_t uint64_t intptr_t uintptr_t "
    "intmax_t uintmax_t int_fast8_t int_fast16_t int_fast32_t int_fast64_t uint_fast8_t "
    "uint_fast16_t uint_fast32_t uint_fast64_t int_least8_t int_least16_t int_least32_t "
    "int_least64_t uint_least8_t uint_least16_t uint_least32_t uint_least64_t "
    # C++ keywords: the header is included from C++ too (an Arduino sketch is C++).
    "and and_eq asm bitand bitor catch char8_t char16_t char32_t class compl concept "
    "consteval constinit const_cast co_await co_return co_yield decltype delete dynamic_cast "
    "explicit export friend mutable namespace new noexcept not not_eq operator or or_eq "
    "private protected public reinterpret_cast requires static_cast template this throw try "
    "typeid typename using virtual xor xor_eq "
    # Macros of Arduino.h a sketch always sees: a struct field named HIGH would not compile.
    "HIGH LOW INPUT OUTPUT INPUT_PULLUP LED_BUILTIN PI HALF_PI TWO_PI DEG_TO_RAD RAD_TO_DEG "
    "EULER SERIAL DISPLAY LSBFIRST MSBFIRST CHANGE FALLING RISING DEFAULT EXTERNAL INTERNAL "
    "min max abs constrain round radians degrees sq bit word byte boolean"
)
# Names generated modules use for themselves, and builtins they call.
_PYTHON_WORDS = ("self cls print len range tuple list dict object int str bool isinstance "
                 "ValueError Machine init step")

C_RESERVED = frozenset(_C_WORDS.split())
"""Names :func:`mangle_c` never keeps as written."""

PYTHON_RESERVED = (frozenset(keyword.kwlist) | frozenset(keyword.softkwlist)
                   | frozenset(_PYTHON_WORDS.split()))
"""Names :func:`mangle_python` never keeps as written."""


def _mangle(name: str, reserved: frozenset[str]) -> str:
    plain = _PLAIN.match(name) is not None and name[0].isalpha()
    if plain and not name.startswith(_ESCAPE_MARK) and name not in reserved:
        return name
    words = "_".join(word for word in _WORDS.findall(name) if word.isascii())
    encoded = name.encode("utf-8").hex()
    return f"{_ESCAPE_MARK}{words}_{encoded}" if words else f"{_ESCAPE_MARK}{encoded}"


def mangle_c(name: str) -> str:
    """The C identifier part for ``name``: ASCII, injective, never a C keyword or header name."""
    return _mangle(name, C_RESERVED)


def mangle_python(name: str) -> str:
    """The Python identifier part for ``name``: ASCII (MicroPython has no unicode names; CPython
    folds some unicode names together), injective, never a keyword."""
    return _mangle(name, PYTHON_RESERVED)


def mangle_value(value: int | float | str) -> str:
    """The identifier part for a value of a random source or enum input: integers as digits
    (``0n3`` for -3: no name starts with a digit), names through :func:`mangle_c`.

    A value is only ever used after a prefix (``robot_rnd_Dice__3``), so every target spells
    it this way.
    """
    if isinstance(value, bool | float):
        raise TypeError(f"{value!r} has no identifier: only integers and names do")
    if isinstance(value, int):
        return str(value) if value >= 0 else f"0n{-value}"
    return mangle_c(value)
