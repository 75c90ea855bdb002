"""Time and memory of reading a long input script (`ScriptedInputs.from_csv`).

Run: ``python tests/benchmarks/bench_script.py [--rows 1000000] [--also CHECKOUT]``
(``--also``: the same reader from another checkout, e.g. ``git worktree add /tmp/old REV``.)

Writes a CSV of ``--rows`` rows (10 ms apart, the obstacle detector alternating 0/1) and reads
it in a fresh process per reader, so each peak memory (``ru_maxrss``) is that reader's alone.
The baseline is the simplest hand-written reader: ``csv.reader`` into a list of
``(milliseconds, {name: int})`` rows, with no checks at all. Prints wall and CPU seconds
(``time.thread_time_ns``) and peak memory, and the ratio to the baseline within this run.
"""

from __future__ import annotations

import argparse
import csv
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"


def _baseline(path: Path) -> int:
    rows = []
    with path.open(newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle)
        next(reader)
        for t, value in reader:
            rows.append((round(float(t) * 1000), {"Obstacle_detector": int(value)}))
    return len(rows)


def _fsm_engine(path: Path, root: Path = ROOT) -> int:
    sys.path.insert(0, str(root))
    from fsm_engine.loader import load_machine
    from fsm_engine.providers.inputs import ScriptedInputs

    return len(ScriptedInputs.from_csv(path, load_machine(MACHINE)).times_ms)


READERS = {"baseline (csv.reader, no checks)": _baseline, "ScriptedInputs.from_csv": _fsm_engine}


def _measure(reader: str, path: Path) -> dict[str, float]:
    """In this process: read ``path`` with ``reader`` (a name, or a checkout to import
    fsm-engine from); wall s, CPU s, rows, peak MB."""
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    wall, cpu = time.perf_counter_ns(), time.thread_time_ns()
    rows = READERS[reader](path) if reader in READERS else _fsm_engine(path, Path(reader))
    wall, cpu = time.perf_counter_ns() - wall, time.thread_time_ns() - cpu
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"wall_s": wall / 1e9, "cpu_s": cpu / 1e9, "rows": rows,
            "peak_mb": peak / 1024, "growth_mb": (peak - before) / 1024}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--also", metavar="CHECKOUT", help="also measure this checkout's reader")
    parser.add_argument("--measure", nargs=2, metavar=("READER", "CSV"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(_measure(args.measure[0], Path(args.measure[1]))))
        return
    with tempfile.TemporaryDirectory() as where:
        path = Path(where) / "long.csv"
        with path.open("w", encoding="utf-8") as handle:
            handle.write("t,Obstacle_detector\n")
            handle.writelines(f"{i / 100:.2f},{i % 2}\n" for i in range(args.rows))
        size_mb = path.stat().st_size / 1e6
        print(f"{args.rows} rows, {size_mb:.1f} MB")
        results = {}
        for reader in [*READERS, *([args.also] if args.also else [])]:
            done = subprocess.run([sys.executable, __file__, "--measure", reader, str(path)],
                                  capture_output=True, text=True, check=True)
            results[reader] = json.loads(done.stdout)
        base = results[next(iter(READERS))]
        print(f"{'reader':34} {'wall s':>7} {'CPU s':>7} {'peak MB':>8} {'x CPU':>6} {'x MB':>6}")
        for reader, got in results.items():
            print(f"{reader:34} {got['wall_s']:7.2f} {got['cpu_s']:7.2f} {got['peak_mb']:8.0f} "
                  f"{got['cpu_s'] / base['cpu_s']:6.2f} {got['peak_mb'] / base['peak_mb']:6.2f}")


if __name__ == "__main__":
    main()
