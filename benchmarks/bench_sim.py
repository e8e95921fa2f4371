"""Speed of the simulated grasp trials (issue 7 targets): one trial >= 20x faster than real time,
a full knowledge-base sweep < 10 min on 2 cores.

    .venv/bin/python benchmarks/bench_sim.py             # both measurements
    .venv/bin/python benchmarks/bench_sim.py --no-sweep  # the single-trial ratios only

One trial: a representative AR10 trial (the paper's wood piece, rc.bc), run ``--repeats`` times
after one warm-up in this process; then the spread of the ratio over the paper's 10 objects
(each with the humans' most frequent class, seed 0; the best of ``--repeats`` runs), since a
trial's cost depends on how many contacts its grasp makes. Reported: simulated seconds per
wall-clock second of the whole `run_trial` call (planning with the hand's IK, scene set-up, the physics, the trace), and
its peer in the same process: the bare pybullet stepping of the same world (the AR10 and the
object, same engine settings, same number of steps) with no trial logic and no grasp contacts.
Then the trial's own time inside pybullet's stepSimulation (its contacts included): the ratio
it would reach if everything else cost nothing, i.e. the bound at these settings. Then the same
trial with fewer solver iterations (``--floor-iterations``, default 50, 20, 5): the
constraint solver's share of a trial's wall time, and the ratio the rest of the trial (Python,
collision detection, the articulated-body dynamics) leaves even when the solver costs next to
nothing. The outcomes are printed because fewer iterations are not converged physics (see
`graspkit.sim.scene`): these runs bound the speed, they are not a setting to use.

Sweep: one trial per KB object that fits the hand (`graspkit.sim.batch.eligible_objects`), the
learned grasp class of notebook 07 (`study.HeldOutStrategy`), with joblib on ``--jobs`` workers.
The machine may be shared: the numbers are of this run, printed with the load average.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import sys
import time

import numpy as np
import pybullet as p

from graspkit.kb import load_kb
from graspkit.labels import load_labels
from graspkit.sim import PhysicsParams, TrialSpec, run_trial, study, sweep_kb
from graspkit.sim.ar10 import AR10Hand
from graspkit.sim.objects import make_object
from graspkit.sim.scene import Scene

TARGET_REALTIME, TARGET_SWEEP_S = 20.0, 600.0


def bare_stepping(spec: TrialSpec, n_steps: int, physics: PhysicsParams) -> float:
    """Wall seconds of stepping the trial's world (hand + object on the table) n_steps times."""
    with Scene(physics) as scene:
        scene.add_object(make_object(spec.features()), (0.0, 0.0), (0, 0, 0, 1))
        hand = AR10Hand().load(scene.client, np.array([0.0, 0.0, 0.15]), np.array([0.0, 0.0, 0.0, 1.0]))
        p.createConstraint(hand.body_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0, 0, 0.15],
                           physicsClientId=scene.client)
        hand.set_targets(AR10Hand().plan(spec.grasp_class, (5.0, 4.0, 3.0)).at(0.5))
        t0 = time.perf_counter()
        for _ in range(n_steps):
            p.stepSimulation(physicsClientId=scene.client)
        return time.perf_counter() - t0


@contextlib.contextmanager
def engine_clock():
    """Wall seconds spent inside pybullet's stepSimulation while the block runs (a list of one
    float, filled in as it goes). Patches the module attribute the trial code calls; restored on exit.
    The wrapper adds about 1 us per step (some 2 ms to a 1864-step trial)."""
    real, spent = p.stepSimulation, [0.0]

    def timed_step(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return real(*args, **kwargs)
        finally:
            spent[0] += time.perf_counter() - t0

    p.stepSimulation = timed_step
    try:
        yield spent
    finally:
        p.stepSimulation = real


def engine_bound(engine_s: list[float], wall_s: list[float], sim_s: float, iterations: int) -> None:
    """The trial's own physics steps (its contacts included) against the rest of the trial: the
    ratio the trial would reach if everything but pybullet's stepping cost nothing."""
    e, w = float(np.median(engine_s)), float(np.median(wall_s))
    print(f"  inside stepSimulation: median {e:.3f} s of {w:.3f} s ({e / w:.0%}); the rest of the trial (planning, "
          f"sensing, commands, trace) {w - e:.3f} s")
    print(f"  with the rest costing nothing the trial would run at {sim_s / e:.1f}x real time "
          f"(the bound at {iterations} iterations; the bare stepping above has no contacts)")


def solver_floor(spec: TrialSpec, physics: PhysicsParams, iterations: list[int], repeats: int,
                 wall_s: float) -> None:
    """The same trial with fewer solver iterations: how much of its wall time the solver takes."""
    print("  the same trial with fewer solver iterations (not converged physics; the outcome is shown):")
    for n in sorted(set(iterations), reverse=True):
        fewer = dataclasses.replace(physics, solver_iterations=n)
        outs = [run_trial(spec, fewer) for _ in range(repeats)]
        w = float(np.median([o.wall_time_s for o in outs]))
        print(f"    {n:3d} iterations: {outs[0].outcome:10s} median {w:.3f} s -> {outs[0].sim_time_s / w:5.1f}x "
              f"({wall_s / w:.2f}x as fast as with {physics.solver_iterations})")
        fewest = (n, w, outs[0].sim_time_s)
    n, w, sim_s = fewest
    print(f"  {physics.solver_iterations} -> {n} iterations saves {1 - w / wall_s:.0%} of the trial's wall time; the rest "
          f"of the trial alone runs at about {sim_s / w:.1f}x real time, so {TARGET_REALTIME:g}x needs a solver "
          f"that costs next to nothing")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-sweep", action="store_true")
    ap.add_argument("--solver-iterations", type=int, default=PhysicsParams().solver_iterations)
    ap.add_argument("--floor-iterations", type=int, nargs="*", default=[50, 20, 5],
                    help="also run the trial with these solver iterations (none: skip)")
    args = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")

    row = load_kb().set_index("id").loc["paper-wood-piece"]
    spec = TrialSpec.from_features("paper-wood-piece", row, "rc.bc", seed=0, keep_trace=True)
    physics = PhysicsParams(solver_iterations=args.solver_iterations)
    print(f"solver iterations {physics.solver_iterations}")
    run_trial(spec, physics)  # warm-up: the hand's per-class virtual-finger model is fitted once per process
    outs, engine = [], []
    for _ in range(args.repeats):
        with engine_clock() as spent:
            outs.append(run_trial(spec, physics))
        engine.append(spent[0])
    sim_s = outs[0].sim_time_s
    wall = np.array([o.wall_time_s for o in outs])
    steps = int(round(sim_s / PhysicsParams().time_step_s))
    bare = np.array([bare_stepping(spec, steps, physics) for _ in range(args.repeats)])
    rt_trial, rt_bare = sim_s / np.median(wall), sim_s / np.median(bare)
    print(f"one trial ({outs[0].outcome}, {sim_s:.2f} s simulated, {steps} steps):")
    print(f"  run_trial        median {np.median(wall):.3f} s  -> {rt_trial:5.1f}x real time "
          f"(target >= {TARGET_REALTIME:g}x: {'met' if rt_trial >= TARGET_REALTIME else 'NOT met'})")
    print(f"  bare stepping    median {np.median(bare):.3f} s  -> {rt_bare:5.1f}x real time (peer)")
    print(f"  trial / bare wall-time ratio {np.median(wall) / np.median(bare):.2f}")
    engine_bound(engine, list(wall), sim_s, physics.solver_iterations)
    if args.floor_iterations:
        solver_floor(spec, physics, args.floor_iterations, args.repeats, float(np.median(wall)))

    # one object's trial is one contact configuration: the spread over the paper's 10 objects
    kb, labels = load_kb(), load_labels()
    rows, human = kb.set_index("id"), study.human_top(labels)
    ratios, bounds = [], []
    for oid in study.paper10_ids(labels):
        s10 = TrialSpec.from_features(oid, rows.loc[oid], human[oid], seed=0, keep_trace=True)
        runs = []
        for _ in range(args.repeats):
            with engine_clock() as spent:
                runs.append((run_trial(s10, physics), spent))
        o, spent = min(runs, key=lambda r: r[0].wall_time_s)
        if o.sim_time_s == 0.0:  # planning failed before any physics: no ratio to report
            print(f"  {oid:28s} {human[oid]:6s} {o.outcome:12s} (no physics ran)")
            continue
        ratios.append(o.sim_time_s / o.wall_time_s)
        bounds.append(o.sim_time_s / spent[0])
        print(f"  {oid:28s} {human[oid]:6s} {o.outcome:12s} {o.sim_time_s:5.2f} s simulated -> {ratios[-1]:5.1f}x "
              f"(stepping alone {bounds[-1]:5.1f}x)")
    print(f"  the paper's objects with a simulated trial ({len(ratios)}; human class, seed 0, best of "
          f"{args.repeats}): median {np.median(ratios):.1f}x, range {min(ratios):.1f}-{max(ratios):.1f}x; "
          f"their stepping alone {min(bounds):.1f}-{max(bounds):.1f}x")
    if args.no_sweep:
        return 0

    strategy = study.HeldOutStrategy(kb, labels)
    t0 = time.perf_counter()
    sweep = sweep_kb(kb, lambda r: strategy.predict(r["id"]), n_jobs=args.jobs, physics=physics)
    elapsed = time.perf_counter() - t0
    n = len(sweep.table)
    print(f"full-KB sweep: {n} trials on {args.jobs} workers in {elapsed:.1f} s ({n / elapsed:.2f} trials/s, "
          f"success {sweep.success_rate():.2f}); target < {TARGET_SWEEP_S:.0f} s: "
          f"{'met' if elapsed < TARGET_SWEEP_S else 'NOT met'}")
    serial_estimate = float(sweep.table["wall_time_s"].sum())
    print(f"  sum of per-trial wall times {serial_estimate:.1f} s -> parallel speed-up {serial_estimate / elapsed:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
