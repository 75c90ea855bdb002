"""The LibYAML fast reader gives exactly what the pure-Python reader gives, or gives up.

``read_clean`` must either return ``None`` (the general reader then reads and reports) or the
same data, value and key positions and scalar styles as the pure-Python reader. The texts below
cover every way of writing a value in a clean file (so the fast path is really taken and
compared), and every construct it must give up on (so no diagnostic can change).
"""

from __future__ import annotations

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.documents import HAVE_LIBYAML, read_yaml_source, text_source
from fsm_engine.documents.fast_yaml import read_clean
from fsm_engine.errors import DocumentError
from tests.paths import SHIPPED_MACHINES

pytestmark = pytest.mark.skipif(not HAVE_LIBYAML, reason="PyYAML without LibYAML has no fast path")

CLEAN = [
    "a: 1\n",
    "---\na: 1\n...\n",
    "a: {b: [1, 2.5, -3, 0x1F, 0o17, true, False, null, ~, .5, 1e3], c: {}}\nd: []\n",
    "'quoted key': \"double\"\nplain: it's fine\n",
    "a: 'it''s'\nb: \"tab\\tand \\u00e9 and \\U0001F600\"\n",
    "a: |\n  line one\n  line two\nb: >\n  folded\n  text\n",
    "a: plain\n  continued on a second line\n",
    "a: 'quoted\n  on two lines'\n",
    "list:\n  - one\n  - {x: 1}\n  - [a, b]\n  -\n    - nested\n",
    "# a comment\na: 1  # another\n\n\nb: x:y\n",
    "a: on\nb: yes\nc: 'true'\nd: 1.0\ne: -0.0\nf: +1\n",
    "name: Café\nu: \u00e9\u4e2d\U0001F600\nls: \"a\u2028b\"\nnel: \"a\u0085b\"\n",
    "a: {b: c}\r\nd: e\r\n",
    "key with spaces: value with spaces\n",
    "a: " + "[" * 19 + "]" * 19 + "\n",  # 20 levels with the root: the deepest allowed
]

REFUSED_OR_OTHER = [
    "a: &x 1\nb: *x\n",
    "a: !!str 1\n",
    "a: 1\na: 2\n",
    "1: a\n",
    "? [a]\n: b\n",
    "a:\n",
    "a: [b?c]\n",
    "a: {b: c{d}\n",
    "a: .nan\n",
    "a: 1e999\n",
    "a: \"\\ud800\"\n",
    "a: 1\n---\nb: 2\n",
    "- a\n",
    "",
    "a:\tb\n",
    "a: " + "[" * 20 + "]" * 20 + "\n",  # one level too deep (E007)
    "a: b: c\n",
    "nel: a\u0085b\n",
    "ls: a\u2028b\n",
]


def pure(text: str) -> object:
    """The pure-Python reader's document (data repr, positions, styles) or its diagnostics."""
    try:
        doc = read_yaml_source(text_source(text, "t.yaml", "machine"), fast=False)
    except DocumentError as exc:
        return exc.diagnostics
    return repr(doc.data), dict(doc.values), dict(doc.keys), dict(doc.scalars)


def both(text: str) -> object:
    """What the reader gives with LibYAML allowed, as :func:`pure` shows it."""
    try:
        doc = read_yaml_source(text_source(text, "t.yaml", "machine"), fast=True)
    except DocumentError as exc:
        return exc.diagnostics
    return repr(doc.data), dict(doc.values), dict(doc.keys), dict(doc.scalars)


def fast(text: str) -> object:
    doc = read_clean(text_source(text, "t.yaml", "machine"))
    if doc is None:
        return None
    return repr(doc.data), dict(doc.values), dict(doc.keys), dict(doc.scalars)


@pytest.mark.parametrize("text", CLEAN)
def test_a_clean_file_is_read_fast_and_as_the_pure_reader_reads_it(text: str) -> None:
    """Each way of writing values: the fast path is taken, and gives the pure reader's result."""
    got = fast(text)
    assert got is not None
    assert got == pure(text)


@pytest.mark.parametrize("text", CLEAN)
def test_scalar_styles_answer_lookups_as_the_pure_readers_dict(text: str) -> None:
    """The fast reader keeps scalar styles compactly (only those not plain and verbatim);
    lookups, membership and length are still those of the pure reader's dict, for every
    value path (collections have no style) and for a path that is not in the file."""
    source = text_source(text, "t.yaml", "machine")
    fast_doc = read_clean(source)
    pure_doc = read_yaml_source(source, fast=False)
    assert fast_doc is not None
    assert len(fast_doc.scalars) == len(pure_doc.scalars)
    for path in [*pure_doc.values, ("no", "such", 0)]:
        assert (path in fast_doc.scalars) is (path in pure_doc.scalars)
        assert fast_doc.scalars.get(path) == pure_doc.scalars.get(path)
    assert list(fast_doc.scalars) == list(pure_doc.scalars)


@pytest.mark.parametrize("path", SHIPPED_MACHINES, ids=lambda p: p.stem)
def test_the_shipped_machines_are_read_fast(path: object) -> None:
    text = path.read_text(encoding="utf-8")  # type: ignore[attr-defined]
    got = fast(text)
    assert got is not None
    assert got == pure(text)


@pytest.mark.parametrize("text", REFUSED_OR_OTHER)
def test_what_is_refused_or_read_otherwise_is_left_to_the_general_reader(text: str) -> None:
    """Anchors, tags, duplicate and non-text keys, empty values, flow stops, non-finite numbers,
    lone surrogates, several documents, a non-mapping root, tabs, deep nesting, syntax errors:
    the fast reader gives up, so the general reader's diagnostics (or reading) stand."""
    assert fast(text) is None
    assert both(text) == pure(text)


VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner,
                                                                max_size=3),
    max_leaves=12,
)
STYLES = st.sampled_from([None, "'", '"', "|", ">"])


@given(value=st.dictionaries(st.text(max_size=5), VALUES, min_size=1, max_size=4),
       flow=st.sampled_from([None, True, False]), style=STYLES, width=st.sampled_from([8, 80]))
def test_dumped_documents_read_fast_as_the_pure_reader_reads_them(
        value: dict[str, object], flow: bool | None, style: str | None, width: int) -> None:
    """Random data written in every style PyYAML can write: fast == pure whenever the fast
    reader does not give up."""
    text = yaml.safe_dump(value, default_flow_style=flow, default_style=style, width=width,
                          allow_unicode=True)
    got = fast(text)
    if got is not None:
        assert got == pure(text)
