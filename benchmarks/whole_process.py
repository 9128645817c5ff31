"""Benchmark of the whole command a user runs: ``eurocheck CASE`` from process start to exit.

Run::

    python benchmarks/whole_process.py [--repeat 5] [--quick]

Rows (each the median of ``--repeat`` runs, one after the other in this one invocation, so
that they are compared under the same machine load):

1. the 3210-passage sweep (20 m simply supported span, n0 = 5 Hz, HSLM-A1..A10, 100–420 km/h
   at 1 km/h, 3 modes to the EN 1990 A2 cut-off), ``--format json,csv``, default ``--jobs``;
2. the same with ``--jobs 1``;
3. ``examples/box-girder-20m.yaml`` with all four outputs (report included);
4. ``eurocheck --version``.

Each row prints the wall time, the peak resident memory of the process and, for case runs, the
split the command itself reports with ``--timings`` (import, case + rules, model, solve,
checks, results, outputs), so the next bottleneck is visible. For scale: KTH BeamDyn needs
7.5 s for row 1 on this 2-core machine (headless under Node, as measured for the issue).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SWEEP = """\
name: Benchmark sweep, 20 m span, n0 = 5 Hz
bridge:
  spans: [20 m]
  bending_stiffness: 1.6211e10 N*m**2
  mass: 10 t/m
  damping: 1 %
  construction: prestressed-concrete
  supports: [pinned, pinned]
  track: ballasted
line:
  max_line_speed: 350 km/h
analysis:
  trains: [HSLM-A]
  speeds: {min: 100 km/h, max: 420 km/h, step: 1 km/h, refine: false}
  models: [moving-force]
"""

TARGETS = {
    "sweep, json+csv, default jobs": 1.5,
    "sweep, json+csv, --jobs 1": 2.5,
    "box-girder-20m, all outputs": 4.0,
    "eurocheck --version": 0.3,
}


def run_once(args: list[str], cwd: Path) -> tuple[float, float, dict[str, float]]:
    """Wall time [s], peak RSS [MB] and the command's own time split of one run."""
    env = {**os.environ, "SOURCE_DATE_EPOCH": "0"}
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err_file:
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-m", "eurocheck.cli", *args],
            cwd=cwd,
            env=env,
            stdout=out,
            stderr=err_file,
        )
        _, status, usage = os.wait4(proc.pid, 0)  # this child's own peak memory
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        err_file.seek(0)
        err = err_file.read()
    if proc.returncode not in (0, 1):
        raise SystemExit(f"eurocheck {' '.join(args)} failed ({proc.returncode}):\n{err}")
    split: dict[str, float] = {}
    for line in err.splitlines():
        if line.startswith("timings: "):
            split = json.loads(line[len("timings: ") :])
    return wall, usage.ru_maxrss / 1024.0, split


def bench(name: str, args: list[str], cwd: Path, repeat: int) -> dict:
    runs = [run_once(args, cwd) for _ in range(repeat)]
    walls = [r[0] for r in runs]
    split_keys = list(runs[0][2])
    split = {k: statistics.median(r[2].get(k, 0.0) for r in runs) for k in split_keys}
    return {
        "name": name,
        "median_s": statistics.median(walls),
        "min_s": min(walls),
        "rss_mb": max(r[1] for r in runs),
        "split": split,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="one run each, coarse sweep (smoke)")
    a = ap.parse_args()
    repeat = 1 if a.quick else a.repeat
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        case = tmp / "sweep.yaml"
        text = SWEEP.replace("step: 1 km/h", "step: 20 km/h") if a.quick else SWEEP
        case.write_text(text, encoding="utf-8")
        box = ROOT / "examples" / "box-girder-20m.yaml"
        rows = [
            bench(
                "sweep, json+csv, default jobs",
                [str(case), "--out", str(tmp / "a"), "--format", "json,csv", "-q", "--timings"],
                tmp,
                repeat,
            ),
            bench(
                "sweep, json+csv, --jobs 1",
                [
                    str(case),
                    "--out",
                    str(tmp / "b"),
                    "--format",
                    "json,csv",
                    "-q",
                    "--timings",
                    "--jobs",
                    "1",
                ],
                tmp,
                repeat,
            ),
            bench(
                "box-girder-20m, all outputs",
                [str(box), "--out", str(tmp / "c"), "-q", "--timings"],
                tmp,
                repeat,
            ),
            bench("eurocheck --version", ["--version"], tmp, repeat),
        ]
    print(f"whole process, median of {repeat} (cores: {os.cpu_count()})")
    print(f"{'case':34s} {'median':>8s} {'min':>8s} {'target':>8s} {'peak RSS':>9s}")
    for r in rows:
        target = TARGETS[r["name"]]
        print(
            f"{r['name']:34s} {r['median_s']:7.2f}s {r['min_s']:7.2f}s {target:7.1f}s "
            f"{r['rss_mb']:7.0f}MB"
        )
    print("\nwhere the time goes (median seconds, as the command reports with --timings)")
    keys = list(dict.fromkeys(k for r in rows for k in r["split"]))
    if keys:
        print(f"{'case':34s} " + " ".join(f"{k:>12s}" for k in keys))
        for r in rows:
            if r["split"]:
                print(f"{r['name']:34s} " + " ".join(f"{r['split'].get(k, 0):12.3f}" for k in keys))


if __name__ == "__main__":
    main()
