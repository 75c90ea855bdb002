"""How long loading a machine file takes: the robot, and generated machines up to 10,000 states.

Run: ``python tests/benchmarks/bench_load.py [--sizes 100,1000,10000] [--repeat 5]``

Each generated file has N states and 4 transitions per state (4N in all: 40,000 for 10,000
states), written as the shipped robot is (flow mappings, one per line), with three bool inputs
and guards mixing inputs and ``after``. Per file it prints the best of ``--repeat`` runs, CPU
time (``time.thread_time_ns``) beside wall time, for:

- ``yaml.load (C)`` — the baseline: the simplest way to read the file, ``yaml.load`` with
  LibYAML's ``CSafeLoader`` (no positions, none of the strictness);
- ``LibYAML events`` — only pulling LibYAML's events, the floor of any reader built on them;
- ``strict read (C)`` / ``strict read (pure)`` — :func:`fsm_engine.documents.read_yaml_source`
  with LibYAML's parser (the fast reader, :mod:`fsm_engine.documents.fast_yaml`) and with the
  pure-Python one;
- ``schema (fast check)`` / ``schema (jsonschema)`` — :func:`schema_diagnostics` of the read
  document (the fast exact check; jsonschema runs only on a file it refuses), and jsonschema's
  ``iter_errors`` over the same data, what the check cost before;
- ``semantic checks`` — :func:`fsm_engine.checks.check_document` (references, guards ...);
- ``load_machine`` — the whole load: read, schema, semantic checks, the frozen Machine.

Ratios are to the baseline within the same run. The load average is printed before and after,
and ``reference`` is a fixed piece of pure-Python work (a loop of a million additions) timed the
same way, so runs on a shared machine can be scaled to a quiet one.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine.checks import check_document  # noqa: E402
from fsm_engine.documents import (  # noqa: E402
    HAVE_LIBYAML,
    paused_gc,
    read_source,
    read_yaml_source,
    schema_diagnostics,
    schema_validator,
    size_limit,
)
from fsm_engine.loader import load_machine  # noqa: E402

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
GUARDS = ["a and not b", "b and not a and after 300ms", "c and not a and not b",
          "a and b and after 250ms"]


def machine_text(states: int, seed: int = 1) -> str:
    """A valid machine file with ``states`` states and four transitions from each."""
    chooser = random.Random(seed)  # noqa: S311 - reproducible benchmark input
    lines = ["format: 1", f"name: generated_{states}", "tick: 100ms", "initial: S0", "inputs:"]
    lines += [f"  {name}: {{type: bool, default: 0}}" for name in "abc"]
    lines += ["outputs:", "  Motor: {values: [Stop, Go]}", "states:"]
    lines += [f"  S{i}: {{outputs: {{Motor: {'Go' if i % 2 else 'Stop'}}}}}"
              for i in range(states)]
    lines.append("transitions:")
    for i in range(states):
        targets = [(i + 1) % states] + [chooser.randrange(states) for _ in range(3)]
        for target, guard in zip(targets, chooser.sample(GUARDS, 4), strict=True):
            lines.append(f"  - {{from: S{i}, to: S{target}, guard: {guard}}}")
    return "\n".join(lines) + "\n"


def best(run: Callable[[], object], repeat: int) -> tuple[float, float]:
    """The best (CPU seconds, wall seconds) of ``repeat`` runs."""
    cpu, wall = [], []
    for _ in range(repeat):
        started_cpu, started_wall = time.thread_time_ns(), time.perf_counter_ns()
        run()
        cpu.append(time.thread_time_ns() - started_cpu)
        wall.append(time.perf_counter_ns() - started_wall)
    return min(cpu) / 1e9, min(wall) / 1e9


def events(text: str) -> int:
    """Pull every LibYAML event of ``text``; how many there were."""
    parser = yaml.CSafeLoader(text)
    count = 0
    try:
        while parser.check_event():
            parser.get_event()
            count += 1
    finally:
        parser.dispose()
    return count


def reference() -> int:
    """A fixed piece of pure-Python work, to scale numbers from a loaded machine."""
    total = 0
    for i in range(1_000_000):
        total += i
    return total


def report(label: str, path: Path, repeat: int) -> None:
    size = path.stat().st_size
    source = read_source(path, "machine")
    text = source.text
    doc = read_yaml_source(source)
    validator = schema_validator("machine")

    def paused(run: Callable[[], object]) -> Callable[[], object]:
        def call() -> object:  # the loader pauses the cyclic GC the same way
            with paused_gc():
                return run()
        return call

    rows: list[tuple[str, Callable[[], object]]] = [
        ("yaml.load (C)", lambda: yaml.load(text, Loader=yaml.CSafeLoader)),
        ("LibYAML events", lambda: events(text)),
        ("strict read (C)", lambda: read_yaml_source(source, fast=True)),
        ("strict read (pure)", lambda: read_yaml_source(source, fast=False)),
        ("schema (fast check)", paused(lambda: schema_diagnostics(doc))),
        ("schema (jsonschema)", paused(lambda: list(validator.iter_errors(doc.data)))),
        ("semantic checks", paused(lambda: check_document(doc))),
        ("load_machine", lambda: load_machine(path)),
        ("reference", reference),
    ]
    print(f"\n{label}: {size:,} bytes (best of {repeat})")
    print(f"  {'':22}{'CPU ms':>10}{'wall ms':>10}{'x baseline':>12}")
    baseline = None
    for name, run in rows:
        cpu, wall = best(run, repeat)
        baseline = baseline or cpu
        print(f"  {name:22}{cpu * 1e3:10.1f}{wall * 1e3:10.1f}{cpu / baseline:12.2f}")


def load_average() -> str:
    return " ".join(f"{n:.1f}" for n in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100,1000,10000")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"LibYAML available: {HAVE_LIBYAML}; PyYAML {yaml.__version__}; "
          f"Python {sys.version.split()[0]}; load average {load_average()}")
    report("the robot (machines/obstacle_avoider.yaml)", ROBOT, max(args.repeat, 20))
    with tempfile.TemporaryDirectory() as folder, size_limit(64 * 1024 * 1024):
        for states in (int(s) for s in args.sizes.split(",")):
            path = Path(folder) / f"m{states}.yaml"
            path.write_text(machine_text(states), encoding="utf-8")
            load_machine(path)  # it is valid
            report(f"{states:,} states, {4 * states:,} transitions", path,
                   args.repeat if states < 10_000 else max(1, args.repeat // 2))
    print(f"\nload average {load_average()}")


if __name__ == "__main__":
    main()
