"""Time ``fsm-engine`` start-up: median wall and CPU time of 20 runs per command, in new processes.

Run: ``python tests/benchmarks/bench_cli.py [--runs 20]`` from the repository root, with the
package installed (the ``fsm-engine`` script beside the running Python, else ``python -m
fsm_engine``). The baseline is ``python -c pass``: the part of every command no code of ours
can remove. CPU time is the child's user + system time (``resource.getrusage``), beside wall time.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MACHINE = "machines/obstacle_avoider.yaml"


def _fsm_engine() -> list[str]:
    script = Path(sys.executable).with_name("fsm-engine")
    if script.exists():
        return [str(script)]
    found = shutil.which("fsm-engine")
    return [found] if found else [sys.executable, "-m", "fsm_engine"]


def _once(argv: list[str]) -> tuple[float, float]:
    """(wall ms, CPU ms) of one run of ``argv``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter_ns()
    subprocess.run(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=False)
    wall = (time.perf_counter_ns() - start) / 1e6
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = ((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)) * 1000
    return wall, cpu


def main() -> None:
    """Print one line per command: median wall ms, median CPU ms, ratio to the bare interpreter."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=20)
    runs = parser.parse_args().runs
    command = _fsm_engine()
    cases = [("python -c pass (baseline)", [sys.executable, "-c", "pass"]),
             ("fsm-engine --help", [*command, "--help"]),
             (f"fsm-engine validate {MACHINE}", [*command, "validate", MACHINE]),
             (f"fsm-engine run {MACHINE} --ticks 10", [*command, "run", MACHINE, "--ticks",
                                                       "10"])]
    env_note = os.environ.get("PYTHONPROFILEIMPORTTIME")
    if env_note:
        print("warning: PYTHONPROFILEIMPORTTIME is set; times include its overhead")
    for _, argv in cases:  # warm the file cache and .pyc files once
        _once(argv)
    baseline = None
    print(f"{runs} runs each, medians (and the fastest wall time); CPU = the child's user + "
          "system time; x = median wall / the baseline's")
    for name, argv in cases:
        samples = [_once(argv) for _ in range(runs)]
        wall = statistics.median(s[0] for s in samples)
        cpu = statistics.median(s[1] for s in samples)
        fastest = min(s[0] for s in samples)  # the least disturbed run, on a busy machine
        baseline = baseline or wall
        print(f"{name:<58} wall {wall:7.1f} ms (min {fastest:6.1f})  cpu {cpu:7.1f} ms  "
              f"{wall / baseline:5.1f}x")


if __name__ == "__main__":
    main()
