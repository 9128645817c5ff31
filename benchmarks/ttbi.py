"""Benchmark of the train–track–bridge interaction solver (``eurocheck.solvers.ttbi``).

Run::

    OPENBLAS_NUM_THREADS=1 python benchmarks/ttbi.py [--repeat 3] [--quick] [--no-growth]

Cases (dt = 1 ms unless said):

* ``ttb2d-manchester``: the TTB-2D validation case (tests/validation/test_ttbi_ttb2d.py):
  Manchester benchmark vehicle at 200 km/h over the 50.1 m bridge (E 35e9 Pa, I 51.3 m⁴,
  69 000 kg/m, 1 % Rayleigh, 0.3 m elements) on the Zhai (2004) ballasted track, rigid contact.
* ``ave-s103-8car``: the library's ``AVE S103`` (``eurocheck/trains/library/ave_s103.yaml``,
  Goicolea 2014 via TTB-2D: eight cars, car ends 4.76 m / 3.70 m from the bogie centres) at
  285 km/h on the same bridge and track, rigid contact (TTB-2D under GNU Octave: 618 s on this
  machine). The growth table runs its first n cars.
* ``hslm-a1-slab-hertz``: HSLM-A1 (all vehicles) at 300 km/h over a 20 m simply supported
  bridge (EI 1.6211e10 N·m², 10 t/m, 1 %) on ``SlabTrack.paper_v()``, Hertz contact.
* ``hslm-a1-deck-rigid``: a cell of ``examples/studies/additional-damping-vs-ttbi.yaml``:
  HSLM-A1 at 250 km/h on a 10 m span (20 Hz; EI 1.6211e10 N·m², 10 t/m, ζ 1.7 % in its three
  coupled modes), rigid contact, no track (the wheels on the deck, rigid ground off it),
  dt = 1/(20 · 180 Hz) for the 180 Hz cut-off: about 21 500 steps of 144 DOFs.

Every case runs in a fresh subprocess (so the peak resident set size is the case's own): one
warm-up call (it loads the numba kernels from their cache, or compiles them on a fresh
install; reported as "first"), then the median of ``--repeat`` runs. The growth tables show the
wall time against the number of coaches, the modelled track length and the time step.
``--quick``: shortened passages, one run each, in this process (RSS is then the process's
peak so far), reduced growth tables: the smoke test.

Thread limit: the solver's step loop is a numba kernel without BLAS calls; the set-up still uses
BLAS, so set ``OPENBLAS_NUM_THREADS=1`` on a shared machine (tiny BLAS calls fight for cores).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _ave_train(n_cars: int):
    """The first ``n_cars`` cars of the library's AVE S103 (all eight: the train itself)."""
    from eurocheck.checks import load_ruleset
    from eurocheck.trains.catalogue import library_train, vehicles_for
    from eurocheck.trains.vehicles import VehicleTrain

    full = vehicles_for(library_train("AVE S103"), load_ruleset())
    if n_cars == len(full.vehicles):
        return full
    return VehicleTrain(full.vehicles[:n_cars], full.offsets_m[:n_cars], f"AVE S103 x{n_cars}")


def _ttb2d_bridge():
    from eurocheck.structure import Support, build_beam

    return build_beam(
        [50.1], [35e9 * 51.3], [69000.0], [Support.pinned(), Support.pinned()], element_length_m=0.3
    )


def run_case(name: str, quick: bool, **kw):
    """One passage of a named case; ``kw`` varies it (n_cars, approach_m, dt_s)."""
    from eurocheck.solvers.ttbi import solve_ttbi
    from eurocheck.track import BallastedTrack, SlabTrack
    from eurocheck.trains.vehicles import BogieVehicle, VehicleTrain

    dt = kw.get("dt_s", 1e-3)
    if name == "ttb2d-manchester":
        approach = kw.get("approach_m", 51.6)
        return solve_ttbi(
            _ttb2d_bridge(),
            VehicleTrain.single(BogieVehicle.manchester_benchmark()),
            200 / 3.6,
            bridge_damping_ratio=0.01,
            dt_s=dt,
            track=BallastedTrack.zhai_2004(),
            x_start_m=-24.0,
            x_end_m=0.0 if quick else 108.0,
            track_before_m=approach,
            track_after_m=63.9,
            points_m=[25.05],
        )
    if name == "ave-s103-8car":
        train = _ave_train(kw.get("n_cars", 8))
        return solve_ttbi(
            _ttb2d_bridge(),
            train,
            285 / 3.6,
            bridge_damping_ratio=0.01,
            dt_s=dt,
            track=BallastedTrack.zhai_2004(),
            x_end_m=0.0 if quick else None,
        )
    if name == "hslm-a1-slab-hertz":
        from eurocheck.checks import load_ruleset
        from eurocheck.structure import Support, build_beam
        from eurocheck.trains.hslm_vehicles import hslm_a_vehicles

        bridge = build_beam([20.0], [1.6211e10], [10000.0], [Support.pinned(), Support.pinned()])
        return solve_ttbi(
            bridge,
            hslm_a_vehicles("A1", load_ruleset()),
            300 / 3.6,
            bridge_damping_ratio=0.01,
            dt_s=dt,
            track=SlabTrack.paper_v(),
            contact="hertz",
            x_end_m=-20.0 if quick else None,
        )
    if name == "hslm-a1-deck-rigid":
        from eurocheck.checks import load_ruleset
        from eurocheck.structure import Support, build_beam
        from eurocheck.trains.hslm_vehicles import hslm_a_vehicles

        bridge = build_beam([10.0], [1.6211e10], [10000.0], [Support.pinned(), Support.pinned()],
                            element_length_m=0.4)  # fmt: skip
        return solve_ttbi(
            bridge,
            hslm_a_vehicles("A1", load_ruleset()),
            250 / 3.6,
            bridge_damping_ratio=0.017,
            dt_s=kw.get("dt_s", 1 / (20 * 180.0)),
            x_end_m=30.0 if quick else None,
            bridge_damping="modal",
            bridge_modes=3,
        )
    if name == "hslm-a1-slab-hertz-profiles":
        return _profiles_batch(kw.get("batch", 1), quick)
    if name == "hslm-a1-slab-hertz-speeds":
        return _profiles_batch(kw.get("batch", 1), quick, speeds=True)
    raise ValueError(name)


def _profiles_batch(batch: int, quick: bool, speeds: bool = False):
    """HSLM-A1 at 320 km/h over the 20 m deck of ``ttbi-slab-20m-irregular.yaml`` on the
    Paper V slab track with Hertz contact, ``batch`` German low-disturbance rail profiles
    (σ 1 mm in D1, 1–150 m) marched together (``solve_ttbi_batch``); the passage of the
    example (the first wheelset 359 m before the deck, 0.4 s free vibration), shortened with
    ``--quick``. With ``speeds``: the smooth rail at ``batch`` speeds from 320 km/h down in
    10 km/h steps instead (a sweep's batch: each passage to its own end, the track as far as the
    fastest needs). Returns the first lane's result with the batch's CPU time in ``info``."""
    from eurocheck.checks import load_ruleset
    from eurocheck.solvers.ttbi import default_track_after_m, solve_ttbi_batch
    from eurocheck.structure import Support, build_beam
    from eurocheck.track import SlabTrack
    from eurocheck.track.irregularity import spectrum, synthesise
    from eurocheck.track.profiles import SplineProfile
    from eurocheck.trains.hslm_vehicles import hslm_a_vehicles

    rules = load_ruleset()
    bands = rules["en13848-5.wavelength-bands"]
    bands_m = {b: tuple(float(x) for x in bands.param(b)) for b in ("D1", "D2")}
    bridge = build_beam([20.0], [1.6211e10], [10000.0], [Support.pinned(), Support.pinned()],
                        element_length_m=0.5)  # fmt: skip
    train = hslm_a_vehicles("A1", rules)
    v = 320 / 3.6
    x0 = -60.0 if quick else -359.0
    x1 = -20.0 if quick else 20.0 + train.length_m + 0.4 * v
    track = SlabTrack.paper_v()
    if speeds:
        vs = [(320 - 10 * k) / 3.6 for k in range(batch)]
        ends = [x1 - 0.4 * (v - vk) if not quick else x1 for vk in vs]
        profiles = [None] * batch
    else:
        vs, ends, profiles = [v] * batch, [x1] * batch, []
        for k in range(batch):
            real = synthesise(spectrum("german-low"), x0_m=x0 - train.length_m - 10.0,
                              length_m=x1 - x0 + train.length_m + 20.0,
                              wavelengths_m=(1.0, 150.0), seed=1, realisation=k, bands_m=bands_m,
                              sigma_d1_m=1e-3)  # fmt: skip
            profiles.append(SplineProfile(real.x_m, real.r_m))
    c0 = time.process_time()
    out = solve_ttbi_batch(bridge, train, vs, profiles=profiles, bridge_damping_ratio=0.01,
                           dt_s=1e-3, track=track, contact="hertz", x_start_m=x0, x_end_m=ends,
                           track_after_m=default_track_after_m(track, 20.0, max(ends)),
                           bridge_damping="modal", bridge_modes=3)  # fmt: skip
    res = out[0]
    res.info["batch_cpu_s"] = time.process_time() - c0
    return res


def child(name: str, repeat: int, quick: bool, kw: dict) -> None:
    """Run a case in this (fresh) process and print one JSON line."""
    t0 = time.perf_counter()
    res = run_case(name, quick, **kw)
    first = time.perf_counter() - t0
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = run_case(name, quick, **kw)
        walls.append(time.perf_counter() - t0)
    info = res.info
    print(
        json.dumps(
            {
                "first_s": first,
                "wall_s": statistics.median(walls),
                "loop_s": info["loop_s"],
                "n_dofs": info["n_dofs"],
                "n_wheels": info["n_wheels"],
                "n_steps": info["n_steps"],
                "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                "columns": info["columns_computed"],
                "batch": info.get("batch_size", 1),
                "cpu_s": info.get("batch_cpu_s"),
                "factorisation_s": info["factorisation_s"],
            }
        )
    )


def measure(name: str, repeat: int, quick: bool, **kw) -> dict:
    if quick:  # in this process: one import and kernel load for the whole table
        t0 = time.perf_counter()
        res = run_case(name, quick, **kw)
        wall = time.perf_counter() - t0
        i = res.info
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        return {"first_s": wall, "wall_s": wall, "loop_s": i["loop_s"], "n_dofs": i["n_dofs"],
                "n_wheels": i["n_wheels"], "n_steps": i["n_steps"], "rss_mb": rss,
                "columns": i["columns_computed"], "batch": i.get("batch_size", 1),
                "cpu_s": i.get("batch_cpu_s"), "factorisation_s": i["factorisation_s"]}  # fmt: skip
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    args = [sys.executable, __file__, "--child", name, "--repeat", str(repeat)]
    args += ["--kw", json.dumps(kw)] + (["--quick"] if quick else [])
    proc = subprocess.run(args, capture_output=True, text=True, env=env, cwd=ROOT, check=False)
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout + proc.stderr)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-growth", action="store_true")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--kw", default="{}", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.child, a.repeat, a.quick, json.loads(a.kw))
        return
    repeat = 1 if a.quick else a.repeat
    from eurocheck.solvers import ttbi_kernels

    print(
        f"TTBI benchmark: median of {repeat}, numba kernels "
        f"{'on' if ttbi_kernels.HAVE_NUMBA else 'off'}, "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '1 (child)')}"
        + (" [quick: shortened passages]" if a.quick else "")
    )
    head = (
        f"{'case':<22} {'DOFs':>6} {'wheels':>6} {'steps':>6} {'first s':>8} {'wall s':>8} "
        f"{'ms/step':>8} {'RSS MB':>7}"
    )

    def row(label: str, m: dict) -> str:
        return (
            f"{label:<22} {m['n_dofs']:>6} {m['n_wheels']:>6} {m['n_steps']:>6} "
            f"{m['first_s']:>8.2f} {m['wall_s']:>8.2f} {1e3 * m['wall_s'] / m['n_steps']:>8.3f} "
            f"{m['rss_mb']:>7.0f}"
        )

    print(head)
    cases = ["ttb2d-manchester", "hslm-a1-deck-rigid"] if a.quick else [
        "ttb2d-manchester", "ave-s103-8car", "hslm-a1-slab-hertz", "hslm-a1-deck-rigid"
    ]  # fmt: skip
    for name in cases:
        print(row(name, measure(name, repeat, a.quick)), flush=True)
    batch_table(a.quick)
    if a.no_growth:
        return
    print("\ngrowth (wall time against problem size)")
    print(head)
    cars = [1, 2] if a.quick else [1, 2, 4, 8]
    for n in cars:
        print(
            row(f"AVE x{n} cars", measure("ave-s103-8car", repeat, a.quick, n_cars=n)), flush=True
        )
    for ap_m in [50.0, 100.0] if a.quick else [50.0, 100.0, 200.0, 400.0]:
        m = measure("ttb2d-manchester", repeat, a.quick, approach_m=ap_m)
        print(row(f"Manchester track+{ap_m:.0f}m", m), flush=True)
    for dt in [2e-3, 1e-3] if a.quick else [2e-3, 1e-3, 5e-4, 2.5e-4]:
        m = measure("ttb2d-manchester", repeat, a.quick, dt_s=dt)
        print(row(f"Manchester dt {dt * 1e3:g} ms", m), flush=True)


def batch_table(quick: bool) -> None:
    """Core-seconds per passage against the batch size (rail profiles, or speeds, marched
    together), and where a passage's time goes. One run after the warm-up: a batch of 16 full
    passages is minutes; the batch of 1 is the single-passage march."""
    print(
        "\nbatch: HSLM-A1, 20 m deck, slab track, Hertz contact; at 320 km/h on German low "
        "profiles, or on the smooth rail at speeds from 320 km/h down in 10 km/h steps, "
        "marched together" + (" [quick: shortened]" if quick else "")
    )
    print(
        f"{'lanes':<9} {'batch':>5} {'wall s':>8} {'core-s/passage':>15} {'loop s/passage':>15} "
        f"{'factorise s':>11} {'other s':>8} {'speed-up':>8}"
    )
    for lanes in ("profiles", "speeds"):
        base = None
        for size in [1, 4] if quick else [1, 4, 16]:
            m = measure(f"hslm-a1-slab-hertz-{lanes}", 1, quick, batch=size)
            per = m["cpu_s"] / size
            base = base or per
            other = m["wall_s"] - m["loop_s"] * size - m["factorisation_s"]
            print(
                f"{lanes:<9} {size:>5} {m['wall_s']:>8.2f} {per:>15.2f} {m['loop_s']:>15.2f} "
                f"{m['factorisation_s']:>11.3f} {other:>8.2f} {base / per:>7.2f}x",
                flush=True,
            )


if __name__ == "__main__":
    main()
