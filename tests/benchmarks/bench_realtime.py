"""Lateness and drift of the real-time runner: the obstacle-avoider at 100 ms on the wall clock.

Run: ``python tests/benchmarks/bench_realtime.py [--seconds 60]`` (twice that in total: once
idle, once with a busy-loop process on every other core). Prints, per load, the wake-up
lateness after each absolute deadline (mean, p99, max), the drift (last tick's lateness minus
the first's; it would grow with relative sleeps) and the overruns.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine import load_machine  # noqa: E402
from fsm_engine.providers import ScriptedInputs  # noqa: E402
from fsm_engine.realtime import RealtimeRunner, RunReport  # noqa: E402

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"


def spin() -> None:
    """Keep one core busy until killed."""
    while True:
        pass


def measure(seconds: int) -> tuple[RunReport, float]:
    """One real-time run of ``seconds``; the report and the wall time it took."""
    machine = load_machine(MACHINE)
    # An obstacle every 2.3 s, so the machine moves through all its states.
    rows = [(t, {"Obstacle_detector": (t // 2300) % 2}) for t in range(0, seconds * 1000, 2300)]
    runner = RealtimeRunner(machine, inputs=ScriptedInputs(rows), outputs=[lambda o: None])
    start = time.monotonic()
    report = runner.run(until_ms=seconds * 1000)
    return report, time.monotonic() - start


def main() -> None:
    """Measure idle, then with busy-loop processes, and print one line each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=int, default=60)
    args = parser.parse_args()
    cores = os.cpu_count() or 1
    print(f"python {sys.version.split()[0]}, {cores} cores, {args.seconds} s per load, "
          "tick 100 ms")
    for label, busy in (("idle", 0), (f"busy x{max(1, cores - 1)}", max(1, cores - 1))):
        spinners = [multiprocessing.Process(target=spin, daemon=True) for _ in range(busy)]
        for process in spinners:
            process.start()
        try:
            report, wall = measure(args.seconds)
        finally:
            for process in spinners:
                process.terminate()
                process.join()
        late = report.lateness
        print(f"{label:8} ticks {report.ticks}  wall {wall:.3f} s  lateness mean "
              f"{late.mean_ms:.3f} ms  p99 {late.p99_ms:.3f} ms  max {late.max_ms:.3f} ms  "
              f"drift {late.drift_ms:+.3f} ms  overruns {report.overruns}  "
              f"faults {len(report.faults)}")


if __name__ == "__main__":
    main()
