"""Running generated code beside the interpreter: the differential tests' tools.

- :func:`interpreter_trace`: ``fsm-engine run --format jsonl`` on a machine file;
- :func:`build_c_harness`: generated C for many machines, with tests/c/harness.h, in one
  translation unit and one gcc call (the machine has few cores);
- :func:`c_trace` and :func:`python_trace`: the same JSON Lines from the generated C and the
  generated Python module.
"""

from __future__ import annotations

import importlib.util
import io
import json
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from fsm_engine import Interpreter, Machine, ProviderError, State, Transition, load_machine
from fsm_engine.actions import VariableRangeError
from fsm_engine.cli import main
from fsm_engine.cli._tickwriters import JsonlWriter
from fsm_engine.generate import generate_c, generate_python, mangle_c
from fsm_engine.generate.c import number_type
from fsm_engine.providers import ScriptedInputs, random_from_spec
from tests.paths import ROOT

HARNESS = ROOT / "tests" / "c" / "harness.h"
ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
CFLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")


def compiler(name: str = "gcc") -> str:
    """The path of ``name``. gcc and g++ are required: their absence fails the test (.ci/run
    installs them); an optional compiler (clang) is only asked for when installed."""
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"{name} is not installed; .ci/run installs it")
    return path


def interpreter_trace(machine_file: Path, csv: Path, ticks: int, rng: str) -> tuple[str, int]:
    """What ``fsm-engine run FILE --inputs CSV --ticks N --rng RNG --format jsonl`` prints."""
    out, err = io.StringIO(), io.StringIO()
    status = main(["run", str(machine_file), "--inputs", str(csv), "--ticks", str(ticks),
                   "--rng", rng, "--format", "jsonl"], out, err)
    return out.getvalue(), status


def _set_number(machine: Machine, prefix: str) -> list[str]:
    """The glue's ``harness_set_number``: a number read from the script into the input's C
    double through the generated decoder; 1 (refused) outside the range."""
    p = prefix
    cases = []
    for k, item in enumerate(machine.inputs):
        if item.range is None:
            continue
        field = mangle_c(item.name)
        assert number_type(machine, item) == "double"
        # An int beyond 2^53 would round into the range: it is outside it (E531 keeps the
        # range within).
        cases += [f"    case {k}:",
                  "        if (!v->is_float && (v->i < -(1LL << 53) || v->i > (1LL << 53))) "
                  "return 1;",
                  f"        return {p}_decode_{field}(v->is_float ? v->d : (double)v->i, "
                  f"&in->{field}) ? 0 : 1;"]
    return [f"static int {p}_harness_set_number({p}_inputs *in, int k, const h_number *v)", "{",
            "    (void)in; (void)v;", "    switch (k) {", *cases, "    default: return 1;",
            "    }", "}",
            f"static int {p}_harness_number(int k)", "{", "    (void)k;",
            *(f"    if (k == {k}) return 1;" for k, item in enumerate(machine.inputs)
              if item.range is not None), "    return 0;", "}"]


def _variables_glue(machine: Machine, prefix: str) -> list[str]:
    """The glue's variables: how many, their names and values, and the message of a step
    that fails (a bad draw, or an action leaving its range: E521 as ``run`` prints it)."""
    p = prefix
    count = len(machine.variables)
    gets = [f"    case {k}: return (int64_t)m->variables.{mangle_c(v.name)};"
            for k, v in enumerate(machine.variables)]
    lines = [f"static int {p}_harness_variable_count(void) {{ return {count}; }}",
             f"static const char *{p}_harness_variable_name(int k)", "{", "    (void)k;",
             f"    return {f'{p}_names_variables[k]' if count else chr(34) * 2};", "}",
             f"static int64_t {p}_harness_get_variable(const {p}_machine *m, int k)", "{",
             "    (void)m;", "    switch (k) {", *gets, "    default: return 0;", "    }", "}",
             f"static void {p}_harness_failed(const {p}_machine *m, int status, long tick)", "{",
             "    (void)m; (void)status;"]
    if count:
        lines += [f"    if (status == (int){p}_RANGE) {{",
                  f"        const {p}_transition *t = &{p}_transitions[m->range_transition];",
                  f"        int32_t v = {p}_action_targets[m->range_transition][m->range_action];",
                  '        fprintf(stderr, "fsm-engine: error: tick %ld: E521 transition %s -> %s '
                  "(action '%s') would set %s to %lld, outside its range [%ld, %ld]\\n\", tick, "
                  f"{p}_names_states[t->from], {p}_names_states[t->to], "
                  f"{p}_action_texts[m->range_transition][m->range_action], "
                  f"{p}_names_variables[v], (long long)m->range_value, "
                  f"(long){p}_variable_low[v], (long){p}_variable_high[v]);",
                  "        return;", "    }"]
    return [*lines, '    fprintf(stderr, "fsm-engine: error: bad draw at tick %ld\\n", tick);', "}"]


def _glue(machine: Machine, prefix: str) -> str:
    p = prefix
    sets = []
    for k, item in enumerate(machine.inputs):
        field = mangle_c(item.name)
        if item.range is not None:
            continue
        value = "v != 0" if item.type == "bool" else f"({p}_in_{field})v"
        sets.append(f"    case {k}: in->{field} = {value}; break;")
    gets = [f"    case {k}: return (int32_t)m->outputs.{mangle_c(o.name)};"
            for k, o in enumerate(machine.outputs)]
    return "\n".join([
        f'#include "{p}.c"',
        f"static void {p}_harness_set_input({p}_inputs *in, int k, int32_t v)", "{",
        "    (void)in; (void)v;", "    switch (k) {", *sets, "    default: break;", "    }", "}",
        *_set_number(machine, p),
        f"static int {p}_harness_latched(int k)", "{", "    (void)k;",
        *(f"    if (k == {k}) return 1;" for k, item in enumerate(machine.inputs)
          if item.latched),
        "    return 0;", "}",
        f"static int32_t {p}_harness_get_output(const {p}_machine *m, int k)", "{",
        "    (void)m;", "    switch (k) {", *gets, "    default: return 0;", "    }", "}",
        *_variables_glue(machine, p),
        f"#define FSM {p}", f'#include "{HARNESS}"', "#undef FSM", ""])


def write_c(machine: Machine, prefix: str, directory: Path) -> None:
    """Write ``prefix.h`` and ``prefix.c`` for ``machine`` into ``directory``."""
    for generated in generate_c(machine, name=prefix):
        (directory / generated.name).write_text(generated.text, "utf-8")


def build_c_harness(machines: Sequence[tuple[str, Machine]], directory: Path,
                    flags: Sequence[str] = ()) -> Path:
    """One harness binary for every ``(prefix, machine)``: ``binary PREFIX CSV TICKS RNG``."""
    # The harness's common part first (h_number for the glue), then each machine's part.
    parts = ["#include <stdio.h>", "#include <stdlib.h>", "#include <string.h>",
             f'#include "{HARNESS}"']
    for prefix, machine in machines:
        write_c(machine, prefix, directory)
        parts.append(_glue(machine, prefix))
    parts += ["int main(int argc, char **argv)", "{",
              '    if (argc != 5) { fputs("usage: harness MACHINE CSV TICKS RNG\\n", stderr); '
              "return 2; }"]
    parts += [f'    if (strcmp(argv[1], "{p}") == 0) return {p}_harness(argv[2], '
              "atol(argv[3]), argv[4]);" for p, _ in machines]
    parts += ['    fputs("unknown machine\\n", stderr);', "    return 2;", "}", ""]
    unit = directory / "all_machines.c"
    unit.write_text("\n".join(parts), "utf-8")
    binary = directory / "harness"
    result = subprocess.run([compiler(), *CFLAGS, *flags, "-I", str(directory), "-o",
                             str(binary), str(unit)], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr[:4000]
    return binary


def c_trace(binary: Path, prefix: str, csv: Path, ticks: int, rng: str) -> tuple[str, int]:
    """The harness's JSON Lines for one machine, and its exit status."""
    result = subprocess.run([str(binary), prefix, str(csv), str(ticks), rng],
                            capture_output=True, text=True, check=False, encoding="utf-8")
    return result.stdout, result.returncode


def load_module(path: Path) -> ModuleType:
    """Import a generated Python module from its file."""
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_python(machine: Machine, name: str, directory: Path) -> Path:
    """Write the generated module ``name.py``; return its path."""
    (generated,) = generate_python(machine, name=name)
    path = directory / generated.name
    path.write_text(generated.text, "utf-8")
    return path


def _value(module: ModuleType, record: dict[str, Any]) -> str:
    return json.dumps(record, ensure_ascii=False, separators=(",", ":"))


def python_trace(module: ModuleType, machine: Machine, csv: Path, ticks: int,
                 rng: str) -> tuple[str, int]:
    """JSON Lines of the generated module run like ``fsm-engine run``, and the exit status.

    The script's raw values come from the interpreter's CSV reader (that is not what is
    tested); decoding, stepping and every name come from the generated module.
    """
    script = ScriptedInputs.from_csv(csv, machine)
    provider = random_from_spec(rng)
    drawn: dict[str, object] = {}

    def draw(source: int) -> object:
        value = provider.draw(machine.random_sources[source])
        drawn[module.RANDOM[source]] = value
        return value

    raw = list(module.INPUT_DEFAULTS)
    m = module.init()
    lines = []

    def record(tick: int) -> None:
        fired = None
        if m.fired is not None:
            source, target, guard = module.TRANSITIONS[m.fired]
            fired = {"index": m.fired, "from": module.STATES[source],
                     "to": module.STATES[target], "guard": guard}
        values: dict[str, Any] = {
            "tick": tick, "t": tick * module.TICK_MS / 1000, "state": module.STATES[m.state],
            "time_in_state": m.time_in_state_ms / 1000,
            "outputs": dict(zip(module.OUTPUTS, m.outputs, strict=True)),
            "inputs": dict(zip(module.INPUTS, raw, strict=True)),
        }
        if getattr(module, "VARIABLES", ()):  # S24: only a machine with variables
            values["variables"] = dict(zip(module.VARIABLES, m.variables, strict=True))
        values.update({"draws": dict(drawn), "fired": fired})
        if module.FINAL[m.state]:
            values["final"] = True
        lines.append(_value(module, values) + "\n")

    record(0)
    for tick in range(1, ticks + 1):
        if module.FINAL[m.state]:
            break  # S16: the tick that entered a final state was the last
        got = script.read(tick * module.TICK_MS)
        raw = [got.get(name, raw[k]) for k, name in enumerate(module.INPUTS)]
        drawn.clear()
        try:
            module.step(m, [module.decode(k, r) for k, r in enumerate(raw)], draw)
        except (ValueError, RuntimeError):  # a bad draw; an action leaving its range (S22)
            return "".join(lines), 3
        record(tick)
    return "".join(lines), 0


def python_subprocess_ok(path: Path) -> bool:
    """The module imports in a fresh interpreter with nothing but the standard library."""
    code = ("import sys; sys.path[:] = [p for p in sys.path if 'site-packages' not in p]; "
            f"sys.path.insert(0, {str(path.parent)!r}); import {path.stem}; "
            "bad = [n for n in sys.modules if n.split('.')[0] in ('fsm_engine', 'yaml', "
            "'typing', 'dataclasses', 'jsonschema')]; print(bad); sys.exit(1 if bad else 0)")
    result = subprocess.run([sys.executable, "-S", "-c", code], capture_output=True, text=True,
                            check=False)
    return result.returncode == 0


def robot_ring(copies: int) -> Machine:
    """``copies`` obstacle-avoiders in a ring (6 states each): copy k's turns drive on into
    copy k+1. Each state does the robot's work per tick, so the cost per tick of a large machine
    compares with the robot's. Built from the model: the loader refuses files over 1 MiB."""
    robot = load_machine(str(ROBOT))
    states, transitions = [], []
    for k in range(copies):
        states += [State(f"{s.name}_{k}", s.outputs) for s in robot.states]
        for t in robot.transitions:
            ring = t.source.startswith("Turn_")
            target = f"{t.target}_{(k + 1) % copies if ring else k}"
            transitions.append(Transition(len(transitions), f"{t.source}_{k}", target,
                                          t.guard_text, t.guard))
    return Machine(name="robot_ring", description="", tick_ms=robot.tick_ms,
                   initial="Start_0", inputs=robot.inputs, random_sources=robot.random_sources,
                   outputs=robot.outputs, states=tuple(states), transitions=tuple(transitions),
                   safe_outputs=robot.safe_outputs)


def machine_trace(machine: Machine, csv: Path, ticks: int, rng: str) -> tuple[str, int]:
    """``fsm-engine run --format jsonl`` for a machine that is no file: the same interpreter
    and JSON Lines writer the command uses."""
    out = io.StringIO()
    writer = JsonlWriter(out)
    interpreter = Interpreter(machine, inputs=ScriptedInputs.from_csv(csv, machine),
                              rng=random_from_spec(rng))
    try:
        for snapshot in interpreter.run(ticks):
            writer.write(snapshot)
    except (ProviderError, VariableRangeError):
        return out.getvalue(), 3
    return out.getvalue(), 0
