"""Mangling: validated names become identifiers that never collide, in C and in Python."""

from __future__ import annotations

import keyword

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.generate import mangle_c, mangle_python, mangle_value
from fsm_engine.generate.mangle import C_RESERVED, PYTHON_RESERVED
from tests.generate_strategies import HOSTILE_NAMES

MANGLERS = [mangle_c, mangle_python]
RESERVED = {mangle_c: C_RESERVED, mangle_python: PYTHON_RESERVED | frozenset(keyword.kwlist)}

# Valid names: what str.isidentifier() accepts, unicode and all (the loader's rule, E209).
names = st.one_of(
    st.sampled_from(HOSTILE_NAMES),
    st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True),
    st.text(st.characters(categories=["Lu", "Ll", "Lo", "Nd", "Pc"]), min_size=1, max_size=6),
).filter(str.isidentifier)


@pytest.mark.parametrize("mangle", MANGLERS)
@given(a=names, b=names)
def test_two_different_names_never_mangle_to_the_same_identifier(mangle, a: str, b: str) -> None:
    if a != b:
        assert mangle(a) != mangle(b)


@pytest.mark.parametrize("mangle", MANGLERS)
@given(name=names)
def test_a_mangled_name_is_an_ascii_identifier_safe_to_join_with_double_underscore(
        mangle, name: str) -> None:
    result = mangle(name)
    assert result.isascii()
    assert result.isidentifier()
    assert "__" not in result
    assert not result.startswith("_")
    assert not result.endswith("_")
    assert result not in RESERVED[mangle]


@given(a=names, b=names, c=names, d=names)
def test_joined_pairs_never_collide(a: str, b: str, c: str, d: str) -> None:
    """An output and its value are joined with __: (a, b) and (c, d) differ, so do the joins."""
    if (a, b) != (c, d):
        assert f"{mangle_c(a)}__{mangle_c(b)}" != f"{mangle_c(c)}__{mangle_c(d)}"


@pytest.mark.parametrize("name", ["Move_forward", "Obstacle_detector", "Stop", "x1", "A_b_C"])
def test_plain_names_are_kept_as_written(name: str) -> None:
    assert mangle_c(name) == name
    assert mangle_python(name) == name


@pytest.mark.parametrize("name", ["int", "switch", "bool", "true", "HIGH", "NULL", "uint8_t",
                                  "class", "new"])
def test_c_keywords_and_header_names_are_escaped(name: str) -> None:
    assert mangle_c(name) != name
    assert mangle_c(name).startswith("U_")


@pytest.mark.parametrize("name", ["class", "None", "True", "match", "def", "self"])
def test_python_keywords_are_escaped(name: str) -> None:
    assert mangle_python(name) != name


def test_case_only_differences_stay_different() -> None:
    assert len({mangle_c(n) for n in ("Stop", "stop", "STOP")}) == 3


def test_unicode_names_that_python_would_fold_together_stay_different() -> None:
    """CPython reads the identifier 'ﬁ' as 'fi' (NFKC); the mangled names differ."""
    assert mangle_python("ﬁ") != mangle_python("fi")
    assert mangle_c("é") != mangle_c("É")


def test_names_that_look_escaped_are_escaped_too() -> None:
    """A name starting U_ could pose as an escaped one; it is escaped itself."""
    escaped_x = mangle_c("_x")
    assert mangle_c(escaped_x) != escaped_x


@given(st.lists(st.one_of(st.integers(-1000, 1000), names), unique=True, min_size=2,
                max_size=6))
def test_values_of_a_source_never_collide(values: list[int | str]) -> None:
    """Integer and name values of one random source mangle to different identifier parts."""
    mangled = [mangle_value(v) for v in values]
    assert len(set(mangled)) == len(values)
    assert all(("p_" + m).isidentifier() and "__" not in m for m in mangled)
