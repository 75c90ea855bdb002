"""``--lang c``: a machine as C99 — ``NAME.h`` and ``NAME.c``, one ``switch`` on the state.

No heap, no recursion, no floating point unless a number input needs it (:func:`number_type`);
fixed-width integers; ``after`` compared in integer milliseconds; each random source drawn
through the caller's callback at most once per tick, the first time a guard being evaluated
reads it (docs/semantics.md S10). Every identifier is
``<prefix>_<tag>_<mangled name>``; the tags (``state_``, ``out_``, ``in_``, ``rnd_``,
``decode_``) never start a fixed name, and mangled names never contain ``__``, so no two
identifiers collide. Imports the model, the plan and the mangler; never the interpreter.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..codes import E531
from ..errors import Diagnostic, Location, MachineError
from ..expr.ast import after_thresholds
from ..model import Input, Machine, RandomSource, State, Transition, Variable
from .mangle import mangle_c, mangle_value
from .plan import (
    GeneratedFile,
    UnsupportedError,
    expression_code,
    guard_code,
    provenance,
    random_reads,
    refuse,
    translate_guards,
)

__all__ = ["c_string", "generate_c", "number_type"]

_U32_MAX = 2**32 - 1
_BLOCK = 256
_I32 = range(-(2**31), 2**31)
_EXACT = 2**53  # every integer up to this is a double exactly (and Python compares exactly)


def c_string(text: str) -> str:
    """``text`` as a C string literal: printable ASCII as is, every other byte in octal."""
    parts = []
    for byte in text.encode("utf-8"):
        char = chr(byte)
        if char in '\\"?':  # '?' escaped so that no trigraph can form
            parts.append("\\" + char)
        elif 0x20 <= byte < 0x7F:
            parts.append(char)
        else:
            parts.append(f"\\{byte:03o}")
    return '"' + "".join(parts) + '"'


def _comment(text: str) -> str:
    # Text inside /* */: no comment end, no line break, no trigraph or non-ASCII surprises.
    return "".join(c if c.isascii() and c.isprintable() else "?" for c in text).replace(
        "*/", "* /").replace("??", "?-?")


def number_type(machine: Machine, item: Input) -> str:
    """The C type of number input ``item``: ``double``.

    A reading may be fractional whatever the range and the constants (S17: ``35.5`` cm), and
    an integer field would silently truncate it (``x <= 19`` would hold for 19.7), so a
    number input is the one thing that brings floating point into generated C. A double holds
    every integer up to 2^53 exactly and compares like Python.

    Raises:
        MachineError: the range reaches beyond ±2^53, where a double does not hold every
            integer reading exactly (E531).
    """
    assert item.range is not None
    low, high = item.range
    if low >= -_EXACT and high <= _EXACT:
        return "double"
    raise MachineError([Diagnostic(
        E531, f"the C generator cannot compute exactly with number input {item.name}: its "
        f"range [{low}, {high}] reaches beyond ±2^53, where a double does not hold every "
        "integer", item.location or Location(machine.source),
        hint="narrow the range to what the sensor can report")])


def _int32(value: int) -> str:
    """An int32_t constant (INT32_MIN is not a literal C can write as -2147483648)."""
    return "INT32_MIN" if value == -(2**31) else str(value)


def _number_literal(value: int | float) -> str:
    """``value`` as a C double constant: exact, since the range is within ±2^53."""
    return repr(float(value))


class _Guards:
    """The C spelling of each guard construct (see :class:`plan.GuardTarget`)."""

    def __init__(self, prefix: str, time: str, types: dict[str, str]) -> None:
        self.p = prefix
        self.time = time
        self.types = types  # number input name -> its C type

    def after(self, ms: int) -> str:
        # t >= 0 is always true, and gcc -Wextra says so (-Wtype-limits).
        return "true" if ms == 0 else f"t >= {self.time}_C({ms})"

    def const(self, value: bool) -> str:
        return "true" if value else "false"

    def bool_input(self, item: Input, index: int, holds: bool) -> str:
        return f"in->{mangle_c(item.name)}" if holds else f"!in->{mangle_c(item.name)}"

    def enum_input(self, item: Input, index: int, value: int, equal: bool) -> str:
        constant = f"{self.p}_in_{mangle_c(item.name)}__{mangle_c(str(item.values[value]))}"
        return f"in->{mangle_c(item.name)} {'==' if equal else '!='} {constant}"

    def random(self, source: RandomSource, index: int, value: int, equal: bool) -> str:
        read = f"{self.p}_RANDOM({index}, {len(source.values)})"
        constant = f"{self.p}_rnd_{mangle_c(source.name)}__{mangle_value(source.values[value])}"
        return f"{read} {'==' if equal else '!='} {constant}"

    def number_input(self, item: Input, index: int, op: str, value: int | float) -> str:
        return f"in->{mangle_c(item.name)} {op} {_number_literal(value)}"

    def variable(self, item: Variable, index: int, op: str, value: int) -> str:
        # S20: the values before the tick; int32_t against a constant within its range.
        return f"m->variables.{mangle_c(item.name)} {op} {_int32(value)}"

    def negate(self, code: str) -> str:
        return f"!({code})"

    def join(self, op: str, codes: Sequence[str]) -> str:
        return f" {'&&' if op == 'and' else '||'} ".join(f"({code})" for code in codes)


def _enum(name: str, constants: Sequence[str], comment: str) -> list[str]:
    lines = [f"/* {comment} */", "typedef enum {"]
    lines += [f"    {constant} = {index}," for index, constant in enumerate(constants)]
    return [*lines, f"}} {name};", ""]


def _array(ctype: str, name: str, items: Sequence[str], size: str) -> list[str]:
    # C99 has no empty arrays: an empty table holds one unused element.
    body = items or ["0"]
    return [f"const {ctype} {name}[{size if items else 1}] = {{",
            *(f"    {item}," for item in body), "};"]


def generate_c(
    machine: Machine, *, name: str | None = None, machine_file: str = "<string>",
    sha256: str | None = None,
) -> tuple[GeneratedFile, GeneratedFile]:
    """``NAME.h`` and ``NAME.c`` for ``machine``.

    Args:
        machine: the loaded machine.
        name: file base name and identifier prefix (default: the machine's name, mangled).
        machine_file: the machine file's name for the provenance header.
        sha256: hex SHA-256 of the machine file, for the provenance header.

    Raises:
        MachineError: the machine holds a construct C generation does not support (E530).
    """
    p = mangle_c(name if name is not None else machine.name)
    max_after = max((ms for t in machine.transitions for ms in after_thresholds(t.guard)),
                    default=0)
    time = "UINT32" if max_after <= _U32_MAX - machine.tick_ms else "UINT64"
    ctime = time.lower() + "_t"
    types = _number_types(machine)
    guards = _Guards(p, time, types)
    codes = translate_guards(machine, "C", lambda t: guard_code(t.guard, machine, guards))
    _check_raw_ints(machine)
    head = provenance("c", machine_file, sha256).lines()
    header = _header(machine, p, ctime, head, types)
    source = _source(machine, p, time, ctime, codes, head, types)
    return GeneratedFile(f"{p}.h", header), GeneratedFile(f"{p}.c", source)


def _number_types(machine: Machine) -> dict[str, str]:
    """Each number input's C type, by name; every too-wide range reported at once (E531)."""
    types: dict[str, str] = {}
    diagnostics: list[Diagnostic] = []
    for item in machine.inputs:
        if item.range is not None:
            try:
                types[item.name] = number_type(machine, item)
            except MachineError as exc:
                diagnostics += exc.diagnostics
    if diagnostics:
        raise MachineError(diagnostics)
    return types


def _input_type(p: str, item: Input, types: dict[str, str]) -> str:
    """The C type of input ``item``'s logical value."""
    if item.type == "bool":
        return "bool"
    return types.get(item.name) or f"{p}_in_{mangle_c(item.name)}"


def _check_raw_ints(machine: Machine) -> None:
    refuse(machine, "C", [(item.location, f"the raw value {raw} of input {item.name}, which "
                                          "does not fit in 32 bits")
                          for item in machine.inputs for raw in item.raw_values
                          if isinstance(raw, int) and raw not in _I32])


def _banner(p: str, kind: str, head: Sequence[str]) -> list[str]:
    return ["/*", f" * {p}.{kind}: a state machine generated by fsm-engine.",
            *(f" * {_comment(line)}" for line in head), " */"]


def _header(machine: Machine, p: str, ctime: str, head: Sequence[str],
            types: dict[str, str]) -> str:
    lines = _banner(p, "h", head)
    guard = f"{p}_H_INCLUDED"
    lines += [f"#ifndef {guard}", f"#define {guard}", "", "#include <stdbool.h>",
              "#include <stdint.h>", "", "#ifdef __cplusplus", 'extern "C" {', "#endif", ""]
    lines += [f"/* The tick period: call {p}_step() every {machine.tick_ms} ms. */",
              f"#define {p}_TICK_MS UINT32_C({machine.tick_ms})", ""]
    lines += _enum(f"{p}_state", [f"{p}_state_{mangle_c(s.name)}" for s in machine.states],
                   "States, in the order of the machine file.")
    counts = {"STATE": len(machine.states), "INPUT": len(machine.inputs),
              "OUTPUT": len(machine.outputs), "RANDOM": len(machine.random_sources),
              "TRANSITION": len(machine.transitions)}
    if machine.variables:
        counts["VARIABLE"] = len(machine.variables)
    lines += ["enum {", *(f"    {p}_{k}_COUNT = {v}," for k, v in counts.items()), "};", ""]
    for output in machine.outputs:
        lines += _enum(f"{p}_out_{mangle_c(output.name)}",
                       [f"{p}_out_{mangle_c(output.name)}__{mangle_c(v)}" for v in output.values],
                       f"Values of output {_comment(output.name)}.")
    for item in machine.inputs:
        if item.type == "enum":
            lines += _enum(f"{p}_in_{mangle_c(item.name)}",
                           [f"{p}_in_{mangle_c(item.name)}__{mangle_c(str(v))}"
                            for v in item.values],
                           f"Logical values of enum input {_comment(item.name)}.")
    if machine.random_sources:
        lines += _enum(f"{p}_random", [f"{p}_rnd_{mangle_c(s.name)}"
                                       for s in machine.random_sources],
                       "Random sources: the `source` a draw callback is asked for.")
        for source in machine.random_sources:
            constants = [f"{p}_rnd_{mangle_c(source.name)}__{mangle_value(v)}"
                         for v in source.values]
            lines += [f"/* Values of random source {_comment(source.name)}: what its draw "
                      "returns. */", "enum {",
                      *(f"    {c} = {i}," for i, c in enumerate(constants)), "};", ""]
    lines += ["/* The outputs: the current state's value of each output signal. */",
              "typedef struct {"]
    lines += [f"    {p}_out_{mangle_c(o.name)} {mangle_c(o.name)};" for o in machine.outputs]
    lines += ["    uint8_t unused_;  /* no outputs; C99 has no empty struct */"
              ] if not machine.outputs else []
    lines += [f"}} {p}_outputs;", "", "/* The inputs of one tick, as logical values (decode raw "
              f"readings with {p}_decode_*). */", "typedef struct {"]
    for item in machine.inputs:
        note = ""
        if item.range is not None:
            unit = f" {_comment(item.unit)}" if item.unit else ""
            note = f"  /* a number from {item.range[0]} to {item.range[1]}{unit} */"
        elif item.latched:
            note = "  /* latched (S18): true if a true reading was seen since the last step */"
        lines.append(f"    {_input_type(p, item, types)} {mangle_c(item.name)};{note}")
    lines += ["    uint8_t unused_;  /* no inputs; C99 has no empty struct */"
              ] if not machine.inputs else []
    lines += [f"}} {p}_inputs;", ""]
    if machine.variables:
        lines += ["/* The variables (S19): each within its range, changed only by actions. */",
                  "typedef struct {"]
        lines += [f"    int32_t {mangle_c(v.name)};  /* {v.range[0]} to {v.range[1]} */"
                  for v in machine.variables]
        lines += [f"}} {p}_variables;", ""]
    variables = [] if not machine.variables else [
        f"    {p}_variables variables;  /* after the last step's actions (S21) */",
        "    /* Set only when a step returns *_RANGE (S22): which action of which transition",
        "     * would have set its variable to `range_value`. Nothing else changed. */",
        "    int32_t range_transition;", "    int32_t range_action;", "    int64_t range_value;"]
    status = f"typedef enum {{ {p}_OK = 0, {p}_BAD_DRAW = 1, {p}_ENDED = 2 }} {p}_status;"
    if machine.variables:
        status = (f"typedef enum {{ {p}_OK = 0, {p}_BAD_DRAW = 1, {p}_ENDED = 2, {p}_RANGE = 3 "
                  f"}} {p}_status;")
    lines += ["/* The running machine. Read it; change it only through the functions below. */",
              "typedef struct {", f"    {p}_state state;",
              f"    {ctime} time_in_state_ms;  /* 0 on entry; saturates instead of wrapping */",
              "    int32_t fired;  /* index of the transition that fired at the last step, "
              "or -1 */", f"    {p}_outputs outputs;  /* "
              + ("the outputs held: set by the transitions that fired (Mealy)"
                 if machine.is_mealy else "the Moore outputs of `state`") + " */",
              *variables,
              f"}} {p}_machine;", "",
              "/* A transition as the machine file declares it, for logging. */",
              "typedef struct {", f"    {p}_state from;", f"    {p}_state to;",
              "    const char *guard;", f"}} {p}_transition;", "",
              "/* A value as text (as in an input script or a trace), whether it is a number, and",
              " * what it means: for an input's raw value its logical value (0/1 for false/true,",
              " * else the enum value's index); for a random value its index. */",
              "typedef struct {", "    const char *text;", "    bool is_number;",
              "    int32_t value;", f"}} {p}_value;", "",
              "/* What a step did: stepped; or nothing, because a draw failed (S12) or the "
              "machine", " * is in a final state and the run has ended (S16)"
              + (", or an action would leave its variable's range (S22)" if machine.variables
                 else "") + ". */",
              status, "",
              "/* Returns the index of the value drawn for `source` (see the value enums), or a",
              " * negative number for a failed draw. */",
              f"typedef int32_t (*{p}_draw_fn)(void *ctx, int32_t source);", ""]
    lines += ["/* Start: the initial state, time in state 0, its outputs. */",
              f"void {p}_init({p}_machine *m);", "",
              "/* One tick (docs/semantics.md S3-S7): advance time in state, try the state's",
              " * transitions in file order, fire the first whose guard holds. `draw` is called",
              " * at most once per random source, only when a guard reads it; it may be NULL if",
              " * the machine has no random sources. On a bad draw returns *_BAD_DRAW, in a",
              " * final state *_ENDED, and leaves `m` as it was. */",
              f"{p}_status {p}_step({p}_machine *m, const {p}_inputs *in, {p}_draw_fn draw, "
              "void *ctx);", "",
              "/* A draw callback for the RNG disabled: every source takes its declared value. "
              "*/", f"int32_t {p}_draw_disabled(void *ctx, int32_t source);", ""]
    for item in machine.inputs:
        ctype = _input_type(p, item, types)
        arg = "int32_t raw" if all(isinstance(r, int) for r in item.raw_values) else \
            "const char *raw"
        what = "outside its raw values"
        if item.range is not None:
            arg, what = f"{ctype} raw", "outside its range (the reading is its value)"
        lines += [f"/* Input {_comment(item.name)}: the logical value of a raw reading; false "
                  f"if the reading is {what}. */",
                  f"bool {p}_decode_{mangle_c(item.name)}({arg}, {ctype} *value);", ""]
    lines += ["/* Names for logging, indexed like the enums above. */",
              f"extern const char *const {p}_names_states[];",
              f"extern const char *const {p}_names_outputs[];",
              f"extern const char *const *const {p}_names_output_values[];",
              f"extern const char *const {p}_names_inputs[];",
              f"extern const char *const {p}_names_random[];",
              f"extern const {p}_transition {p}_transitions[];",
              f"extern const {p}_outputs {p}_initial_outputs;" if machine.is_mealy
              else f"extern const {p}_outputs {p}_outputs_of_states[];",
              "/* Whether each state is final: entering it ends the run (S16). */",
              f"extern const bool {p}_final_states[];",
              "/* Raw values of each input (none for a number input), its default, values of "
              "each", " * random source. */",
              f"extern const {p}_value *const {p}_input_raw_values[];",
              f"extern const uint16_t {p}_input_raw_counts[];",
              f"extern const {p}_value {p}_input_defaults[];",
              f"extern const {p}_value *const {p}_random_values[];",
              f"extern const uint16_t {p}_random_value_counts[];",
              f"extern const int32_t {p}_random_disabled[];"]
    if machine.safe_outputs is not None:
        lines += ["/* The outputs to drive when something goes wrong (safe_outputs). */",
                  f"extern const {p}_outputs {p}_safe_outputs;"]
    if machine.variables:
        lines += ["/* The variables' names, ranges and values at tick 0; each transition's "
                  "actions as", " * written and the variable each sets (for messages). */",
                  f"extern const char *const {p}_names_variables[];",
                  f"extern const int32_t {p}_variable_low[];",
                  f"extern const int32_t {p}_variable_high[];",
                  f"extern const {p}_variables {p}_initial_variables;",
                  f"extern const char *const *const {p}_action_texts[];",
                  f"extern const int32_t *const {p}_action_targets[];"]
    lines += ["", "#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    return "\n".join(lines)


def _outputs_init(machine: Machine, p: str, values: dict[str, str] | None) -> str:
    if not machine.outputs or values is None:
        return "{0}"
    return "{" + ", ".join(f"{p}_out_{mangle_c(o.name)}__{mangle_c(values[o.name])}"
                           for o in machine.outputs) + "}"


def _value(text: str, is_number: bool, value: int) -> str:
    return f"{{{c_string(text)}, {'true' if is_number else 'false'}, {value}}}"


def _source(machine: Machine, p: str, time: str, ctime: str, codes: dict[int, str],
            head: Sequence[str], types: dict[str, str]) -> str:
    lines = _banner(p, "c", head)
    lines += [f'#include "{p}.h"', ""]
    if any(isinstance(r, str) for i in machine.inputs for r in i.raw_values):
        lines += ["#include <string.h>", ""]
    lines += _tables(machine, p)
    reads = any(random_reads(t.guard, machine) for t in machine.transitions)
    if reads:
        lines += ["", "/* The value of random source K (with COUNT values) this tick: drawn the "
                  "first time a", " * guard reads it (docs/semantics.md S10), the same value "
                  "after that. A draw outside", " * 0..COUNT-1 fails the step; after it nothing "
                  "more is drawn. Locals, not pointers:", " * compilers handle a 10,000-state "
                  "switch quickly only without address-taken locals. */",
                  f"#define {p}_RANDOM(K, COUNT) \\",
                  "    (drawn_##K >= 0 || failed ? drawn_##K \\",
                  "     : (drawn_##K = draw(ctx, K)) >= 0 && drawn_##K < (COUNT) ? drawn_##K \\",
                  "     : (failed = true, drawn_##K = -1))"]
    initial = f"{p}_state_{mangle_c(machine.initial)}"
    start = f"{p}_initial_outputs" if machine.is_mealy else f"{p}_outputs_of_states[{initial}]"
    lines += ["", f"void {p}_init({p}_machine *m)", "{", f"    m->state = {initial};",
              "    m->time_in_state_ms = 0;", "    m->fired = -1;",
              f"    m->outputs = {start};",
              *([f"    m->variables = {p}_initial_variables;", "    m->range_transition = -1;",
                 "    m->range_action = -1;", "    m->range_value = 0;"]
                if machine.variables else []), "}", ""]
    if machine.is_mealy and machine.transitions:
        lines += _mealy_outputs(machine, p)
    lines += [] if not machine.transitions else [
              "/* Fire transition `fired`: enter `next` with time in state 0 and its outputs. "
              "Every", " * transition returns through here, so that no variable merges "
              "thousands of paths", " * (compilers are slow on that). */",
              f"static {p}_status {p}_enter({p}_machine *m, {p}_state next, int32_t fired)",
              "{", "    m->state = next;", "    m->time_in_state_ms = 0;", "    m->fired = fired;",
              f"    {p}_set_outputs(&m->outputs, fired);" if machine.is_mealy
              else f"    m->outputs = {p}_outputs_of_states[next];", f"    return {p}_OK;", "}",
              ""]
    for transition in machine.transitions:
        if transition.actions:
            lines += _fire(machine, p, transition)
    params = f"{p}_machine *m, const {p}_inputs *in, {p}_draw_fn draw, void *ctx"
    step = [f"{p}_status {p}_step({params})", "{", f"    {ctime} t = m->time_in_state_ms;",
            f"    t = t <= {time}_MAX - {p}_TICK_MS ? t + {p}_TICK_MS : {time}_MAX;"]
    states = machine.states
    if len(states) <= _BLOCK:
        lines += [*step, *_switch(machine, p, states, codes)]
    else:
        # gcc's warning passes take time quadratic in a function's switch cases: thousands
        # of states go into blocks of _BLOCK, each its own switch, picked by a first switch.
        blocks = range(0, len(states), _BLOCK)
        for first in blocks:
            lines += [f"static {p}_status {p}_step_block_{first // _BLOCK}({params}, {ctime} t)",
                      "{", *_switch(machine, p, states[first:first + _BLOCK], codes), ""]
        lines += [*step, f"    switch (m->state / {_BLOCK}) {{"]
        lines += [f"    case {k}: return {p}_step_block_{k}(m, in, draw, ctx, t);"
                  for k in range(len(blocks))]
        lines += [f"    default: return {p}_OK;", "    }", "}", ""]
    lines += [f"int32_t {p}_draw_disabled(void *ctx, int32_t source)", "{", "    (void)ctx;",
              f"    return source >= 0 && source < {p}_RANDOM_COUNT ? "
              f"{p}_random_disabled[source] : -1;", "}"]
    for item in machine.inputs:
        lines += _number_decoder(item, p, types[item.name]) if item.range is not None else \
            _decoder(item, p)
    return "\n".join(lines) + "\n"


def _mealy_outputs(machine: Machine, p: str) -> list[str]:
    """``set_outputs(o, fired)``: what transition ``fired`` sets (S27); the others hold."""
    cases = []
    for t in machine.transitions:
        if t.outputs:
            sets = " ".join(f"o->{mangle_c(name)} = {p}_out_{mangle_c(name)}__{mangle_c(value)};"
                            for name, value in t.outputs.items())
            cases.append(f"    case {t.index}: {sets} break;")
    return ["/* The outputs transition `fired` sets (a Mealy machine, S27); the others hold. */",
            f"static void {p}_set_outputs({p}_outputs *o, int32_t fired)", "{",
            "    (void)o;", "    switch (fired) {", *cases, "    default: break;", "    }", "}", ""]


def _switch(machine: Machine, p: str, states: Sequence[State], codes: dict[int, str]
            ) -> list[str]:
    """The locals, the switch over ``states`` and the no-transition ending of a step."""
    read = sorted({k for state in states for t in machine.transitions_from(state.name)
                   for k in random_reads(t.guard, machine)})
    lines = [f"    int32_t drawn_{k} = -1;" for k in read]
    if read:
        lines += ["    bool failed = false;"]
    # Not every machine reads every parameter; the casts keep -Wunused-parameter quiet.
    lines += ["    (void)in;", "    (void)draw;", "    (void)ctx;", "    switch (m->state) {"]
    quiet: list[str] = []
    for state in states:
        transitions = machine.transitions_from(state.name)
        label = f"    case {p}_state_{mangle_c(state.name)}:"
        if state.final:
            lines += [label, f"        return {p}_ENDED;  /* a final state: the run has ended */"]
            continue
        if not transitions:
            quiet.append(label)
            continue
        lines.append(label)
        drew = False
        for t in transitions:
            enter = f"{p}_enter(m, {p}_state_{mangle_c(t.target)}, {t.index})"
            if t.actions:
                enter = f"{p}_fire_{t.index}(m)"
            # Once a guard of this state may have drawn, any later fire first asks whether a
            # draw failed: the failed guard evaluated to something, and must not count.
            drew = drew or bool(random_reads(t.guard, machine))
            if drew:
                enter = f"failed ? {p}_BAD_DRAW : {enter}"
            lines.append(f"        /* {_comment(t.label)}: {_comment(t.guard_text)} */")
            lines.append(f"        if ({codes[t.index]}) return {enter};")
        lines.append("        break;")
    lines += [*quiet, "    default:", "        break;", "    }"]
    if read:
        # After a failed draw the guards go on without drawing (no side effect) and nothing
        # is committed: the caller sees the machine as it was (S12).
        lines += [f"    if (failed) return {p}_BAD_DRAW;"]
    return [*lines, "    m->time_in_state_ms = t;", "    m->fired = -1;", f"    return {p}_OK;",
            "}"]


def _fire(machine: Machine, p: str, transition: Transition) -> list[str]:
    """Fire a transition with actions (S21): each on a copy of the variables, in 64-bit
    arithmetic (exact: E312 keeps every step within 2^62), its range checked before it is
    stored (S22); ``m`` changes only once every one has passed."""
    fields = {v.name: mangle_c(v.name) for v in machine.variables}
    lines = [f"/* {_comment(transition.label)}: {_comment('; '.join(transition.action_texts))} */",
             f"static {p}_status {p}_fire_{transition.index}({p}_machine *m)", "{",
             f"    {p}_variables w = m->variables;", "    int64_t x;"]
    for position, action in enumerate(transition.actions):
        variable = machine.variable(action.target)
        low, high = variable.range
        code = expression_code(action.value, lambda name: f"(int64_t)w.{fields[name]}",
                               lambda value: f"INT64_C({value})")
        lines += [f"    x = {code};",
                  f"    if (x < INT64_C({low}) || x > INT64_C({high})) {{",
                  f"        m->range_transition = {transition.index};",
                  f"        m->range_action = {position};", "        m->range_value = x;",
                  f"        return {p}_RANGE;", "    }",
                  f"    w.{fields[action.target]} = (int32_t)x;"]
    return [*lines, "    m->variables = w;",
            f"    return {p}_enter(m, {p}_state_{mangle_c(transition.target)}, "
            f"{transition.index});", "}", ""]


def _decoder(item: Input, p: str) -> list[str]:
    numeric = all(isinstance(r, int) for r in item.raw_values)
    ctype = "bool" if item.type == "bool" else f"{p}_in_{mangle_c(item.name)}"
    lines = ["", f"bool {p}_decode_{mangle_c(item.name)}({'int32_t' if numeric else 'const char *'}"
             f" raw, {ctype} *value)", "{"]
    for raw, logical in item.encoding:
        if isinstance(logical, bool):
            code = "true" if logical else "false"
        else:
            code = f"{p}_in_{mangle_c(item.name)}__{mangle_c(str(logical))}"
        test = f"raw == {raw}" if numeric else f"strcmp(raw, {c_string(str(raw))}) == 0"
        lines += [f"    if ({test}) {{", f"        *value = {code};", "        return true;",
                  "    }"]
    return [*lines, "    return false;", "}"]


def _number_decoder(item: Input, p: str, ctype: str) -> list[str]:
    assert item.range is not None
    low, high = (_number_literal(bound) for bound in item.range)
    # NaN fails both comparisons: it is outside every range (S17), and so are ±inf.
    return ["", f"bool {p}_decode_{mangle_c(item.name)}({ctype} raw, {ctype} *value)", "{",
            f"    if (raw >= {low} && raw <= {high}) {{", "        *value = raw;",
            "        return true;", "    }", "    return false;", "}"]


def _tables(machine: Machine, p: str) -> list[str]:
    lines: list[str] = []
    lines += _array("char *const", f"{p}_names_states", [c_string(s.name) for s in machine.states],
                    f"{p}_STATE_COUNT")
    lines += _array("char *const", f"{p}_names_outputs",
                    [c_string(o.name) for o in machine.outputs], f"{p}_OUTPUT_COUNT")
    for index, output in enumerate(machine.outputs):
        lines.append(f"static const char *const {p}_names_values_of_output_{index}[] = {{"
                     + ", ".join(c_string(v) for v in output.values) + "};")
    lines += _array("char *const *const", f"{p}_names_output_values",
                    [f"{p}_names_values_of_output_{i}" for i in range(len(machine.outputs))],
                    f"{p}_OUTPUT_COUNT")
    lines += _array("char *const", f"{p}_names_inputs",
                    [c_string(i.name) for i in machine.inputs], f"{p}_INPUT_COUNT")
    lines += _array("char *const", f"{p}_names_random",
                    [c_string(s.name) for s in machine.random_sources], f"{p}_RANDOM_COUNT")
    state_index = {s.name: f"{p}_state_{mangle_c(s.name)}" for s in machine.states}
    lines += _array(f"{p}_transition", f"{p}_transitions",
                    [f"{{{state_index[t.source]}, {state_index[t.target]}, "
                     f"{c_string(t.guard_text)}}}" for t in machine.transitions],
                    f"{p}_TRANSITION_COUNT")
    lines += _array("bool", f"{p}_final_states",
                    ["true" if s.final else "false" for s in machine.states], f"{p}_STATE_COUNT")
    if machine.initial_outputs is not None:  # Mealy (S26): states have no outputs
        lines.append(f"const {p}_outputs {p}_initial_outputs = "
                     f"{_outputs_init(machine, p, dict(machine.initial_outputs))};")
    else:
        lines += _array(f"{p}_outputs", f"{p}_outputs_of_states",
                        [_outputs_init(machine, p, dict(s.outputs)) for s in machine.states],
                        f"{p}_STATE_COUNT")
    for index, item in enumerate(machine.inputs):
        if item.range is not None:
            continue  # a number input has no raw values: its reading is its value
        values = [_value(str(raw), isinstance(raw, int), _logical(item, logical))
                  for raw, logical in item.encoding]
        lines.append(f"static const {p}_value {p}_raw_values_of_input_{index}[] = {{"
                     + ", ".join(values) + "};")
    lines += _array(f"{p}_value *const", f"{p}_input_raw_values",
                    ["0" if item.range is not None else f"{p}_raw_values_of_input_{i}"
                     for i, item in enumerate(machine.inputs)], f"{p}_INPUT_COUNT")
    lines += _array("uint16_t", f"{p}_input_raw_counts",
                    [str(len(i.encoding)) for i in machine.inputs], f"{p}_INPUT_COUNT")
    # A number input's default is its value: its text is what a trace shows (value 0).
    lines += _array(f"{p}_value", f"{p}_input_defaults",
                    [_value(str(i.default), isinstance(i.default, int | float),
                            0 if i.range is not None else _logical(i, i.decode(i.default)))
                     for i in machine.inputs], f"{p}_INPUT_COUNT")
    for index, source in enumerate(machine.random_sources):
        values = [_value(str(v), isinstance(v, int), k) for k, v in enumerate(source.values)]
        lines.append(f"static const {p}_value {p}_values_of_random_{index}[] = {{"
                     + ", ".join(values) + "};")
    lines += _array(f"{p}_value *const", f"{p}_random_values",
                    [f"{p}_values_of_random_{i}" for i in range(len(machine.random_sources))],
                    f"{p}_RANDOM_COUNT")
    lines += _array("uint16_t", f"{p}_random_value_counts",
                    [str(len(s.values)) for s in machine.random_sources], f"{p}_RANDOM_COUNT")
    lines += _array("int32_t", f"{p}_random_disabled",
                    [str(_index(s.values, s.disabled)) for s in machine.random_sources],
                    f"{p}_RANDOM_COUNT")
    if machine.safe_outputs is not None:
        lines.append(f"const {p}_outputs {p}_safe_outputs = "
                     f"{_outputs_init(machine, p, dict(machine.safe_outputs))};")
    if machine.variables:
        lines += _variable_tables(machine, p)
    return lines


def _variable_tables(machine: Machine, p: str) -> list[str]:
    index = {v.name: k for k, v in enumerate(machine.variables)}
    lines = _array("char *const", f"{p}_names_variables",
                   [c_string(v.name) for v in machine.variables], f"{p}_VARIABLE_COUNT")
    lines += _array("int32_t", f"{p}_variable_low", [_int32(v.range[0]) for v in machine.variables],
                    f"{p}_VARIABLE_COUNT")
    lines += _array("int32_t", f"{p}_variable_high",
                    [_int32(v.range[1]) for v in machine.variables], f"{p}_VARIABLE_COUNT")
    lines.append(f"const {p}_variables {p}_initial_variables = {{"
                 + ", ".join(_int32(v.initial) for v in machine.variables) + "};")
    texts, targets = [], []
    for t in machine.transitions:
        if not t.actions:
            texts.append("0")
            targets.append("0")
            continue
        lines.append(f"static const char *const {p}_action_texts_{t.index}[] = {{"
                     + ", ".join(c_string(text) for text in t.action_texts) + "};")
        lines.append(f"static const int32_t {p}_action_targets_{t.index}[] = {{"
                     + ", ".join(str(index[a.target]) for a in t.actions) + "};")
        texts.append(f"{p}_action_texts_{t.index}")
        targets.append(f"{p}_action_targets_{t.index}")
    lines += _array("char *const *const", f"{p}_action_texts", texts, f"{p}_TRANSITION_COUNT")
    lines += _array("int32_t *const", f"{p}_action_targets", targets, f"{p}_TRANSITION_COUNT")
    return lines


def _logical(item: Input, logical: object) -> int:
    if isinstance(logical, bool):
        return int(logical)
    return _index(item.values, logical)


def _index(domain: Sequence[object], value: object) -> int:
    for index, candidate in enumerate(domain):
        if candidate == value and type(candidate) is type(value):
            return index
    raise UnsupportedError(f"the value {value!r}, not one of {list(domain)!r}")
