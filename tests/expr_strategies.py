"""Hypothesis strategies and helpers shared by the guard-language tests."""

from __future__ import annotations

from hypothesis import strategies as st

from fsm_engine.expr.ast import (
    After,
    BoolOp,
    Compare,
    Const,
    Edge,
    Guard,
    LiteralValue,
    Name,
    Not,
    Order,
    Span,
    children,
)
from fsm_engine.expr.parser import KEYWORDS

NO_SPAN = Span(0, 0)

identifiers = st.one_of(
    st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True),
    st.sampled_from(["état", "Δt", "датчик", "センサー", "Turn_left", "TRUE", "And", "_"]),
).filter(lambda s: s not in KEYWORDS)

values: st.SearchStrategy[LiteralValue] = st.one_of(
    st.booleans(), st.integers(-(10**12), 10**12), identifiers
)


def _leaves(
    names: st.SearchStrategy[str], vals: st.SearchStrategy[LiteralValue],
    edge_names: st.SearchStrategy[str],
) -> st.SearchStrategy[Guard]:
    return st.one_of(
        st.builds(After, st.integers(0, 10**9), st.just(NO_SPAN)),
        st.builds(Const, st.booleans(), st.just(NO_SPAN)),
        st.builds(Name, names, st.just(NO_SPAN)),
        st.builds(Edge, edge_names, st.sampled_from(["rose", "fell"]), st.just(NO_SPAN),
                  st.just(NO_SPAN)),
        st.builds(
            Compare,
            names,
            st.sampled_from(["==", "!="]),
            vals,
            st.just(NO_SPAN),
            st.just(NO_SPAN),
            st.just(NO_SPAN),
        ),
    )


numbers: st.SearchStrategy[int | float] = st.one_of(
    st.integers(-(10**12), 10**12),
    st.decimals(min_value=-(10**6), max_value=10**6, places=3).map(float),
)


def orders(names: st.SearchStrategy[str] = identifiers) -> st.SearchStrategy[Guard]:
    """``name < number`` and the other orderings, spans zeroed."""
    return st.builds(Order, names, st.sampled_from(["<", "<=", ">", ">="]), numbers,
                     st.just(NO_SPAN), st.just(NO_SPAN), st.just(NO_SPAN))


def depth(node: Guard) -> int:
    """AST nesting: 0 for a leaf, +1 for each Not / BoolOp."""
    kids = children(node)
    return 1 + max(depth(k) for k in kids) if kids else 0


def guards(
    names: st.SearchStrategy[str] = identifiers,
    vals: st.SearchStrategy[LiteralValue] = values,
    max_leaves: int = 10,
    edge_names: st.SearchStrategy[str] | None = None,
) -> st.SearchStrategy[Guard]:
    """Random guard ASTs (spans zeroed) that the parser can represent: BoolOps of 2+ operands;
    ``rose()`` / ``fell()`` of ``edge_names`` (default: ``names``)."""

    def extend(inner: st.SearchStrategy[Guard]) -> st.SearchStrategy[Guard]:
        return st.one_of(
            st.builds(Not, inner, st.just(NO_SPAN)),
            st.builds(
                BoolOp,
                st.sampled_from(["and", "or"]),
                st.lists(inner, min_size=2, max_size=4).map(tuple),
                st.just(NO_SPAN),
            ),
        )

    leaves = _leaves(names, vals, names if edge_names is None else edge_names)
    return st.recursive(leaves, extend, max_leaves=max_leaves).filter(
        lambda g: depth(g) <= 12
    )


def shape(node: Guard) -> object:
    """The guard as nested tuples without spans, for structural comparison."""
    if isinstance(node, After):
        return ("after", node.ms)
    if isinstance(node, Const):
        return ("const", node.value)
    if isinstance(node, Name):
        return ("name", node.name)
    if isinstance(node, Edge):
        return ("edge", node.op, node.name)
    if isinstance(node, Compare | Order):
        # type() keeps 1 and True apart, which plain tuple equality would not.
        return ("compare", node.name, node.op, type(node.value).__name__, node.value)
    if isinstance(node, Not):
        return ("not", shape(node.operand))
    return (node.op, tuple(shape(op) for op in node.operands))
