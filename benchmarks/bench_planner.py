"""Speed of the trial planner's kinematic replay (`graspkit.sim.contacts`), the largest part of
planning a trial (`graspkit.sim.planning.plan_approach`) outside the hand's own IK.

    .venv/bin/python benchmarks/bench_planner.py             # the paper's 10 objects and 5 thin ones
    .venv/bin/python benchmarks/bench_planner.py --repeats 5

For each (object, class) case: the whole approach planning (`plan_approach`: the fixed-wrist
plan, and the table-following one where the fixed wrist fails), best of ``--repeats``; then the
replay of every placement the table-following planner tries on that object, by
`contacts.replay_many` (all placements at once, exact distances only for the spheres inside the
object's bounding box grown by their radius) and by its peer in the same process: the same
placements replayed one at a time with the exact distance of every sphere, the straightforward
implementation. Both must give the same contacts (checked); the ratio is the speed-up.
"""

from __future__ import annotations

import argparse
import sys
import time
from functools import partial

import numpy as np
import pybullet as p

from graspkit.kb import load_kb
from graspkit.labels import load_labels
from graspkit.sim import TrialSpec, study
from graspkit.sim import contacts as ct
from graspkit.sim import planning as pl
from graspkit.sim.approach import AXES, PRESENTATION, object_sdf
from graspkit.sim.follow import following_placements
from graspkit.sim.hands import get_hand
from graspkit.taxonomy import split

#: Thin objects whose fixed-wrist pinch fails, so that planning also searches table-following plans.
THIN_CASES = (("yale-pencil", "rp.b"), ("yale-cassette", "rp.c"), ("ycb-062-dice", "rp.b"),
              ("yale-cell-phone", "rp.b"), ("yale-marker", "rp.c"))


def exact_one_at_a_time(gc, obj, samples, placements, j_close) -> list[ct.Contacts]:
    """The peer: every sphere's exact distance, one placement at a time."""
    out = []
    for centre, rot_oh in placements:
        local = ((samples.points - centre) @ rot_oh)[None]
        gap = (object_sdf(obj, local.reshape(-1, 3)) - np.tile(samples.radii, local.shape[1])).reshape(local.shape[:-1])
        out += ct._judge(gc, obj, samples, local, gap, j_close)
    return out


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    kb = load_kb().set_index("id")
    top = study.human_top(load_labels())
    cases = [(oid, top[oid]) for oid in study.paper10_ids(load_labels())] + list(THIN_CASES)
    cid = p.connect(p.DIRECT)
    plan_s, fast_s, peer_s = [], [], []
    print(f"{'object':28s} {'class':6s} {'plan':>8s} {'placements':>10s} {'replay':>8s} {'peer':>8s}  ratio")
    for oid, cls in cases:
        spec = TrialSpec.from_features(oid, kb.loc[oid], cls, seed=0)
        hand, gc = get_hand(spec.hand), split(cls)
        try:
            closure = hand.plan(cls, pl.plan_dims(spec))
        except Exception as exc:  # a class the hand cannot size: nothing to plan
            print(f"{oid:28s} {cls:6s} (no closure: {exc})")
            continue
        loaded = hand.load(cid, np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.0, 1.0]))
        plan_s.append(best_of(partial(pl.plan_approach, cid, spec, gc, hand, loaded, closure), args.repeats))
        obj, geo = pl.hand_geometry(cid, spec, gc, hand, loaded, closure)
        samples = pl.closure_samples(cid, loaded, closure)
        j_close = AXES.index(PRESENTATION[gc.name].closes)
        palm = bool(PRESENTATION[gc.name].palm)
        placements = [] if palm else [(c[:, None, :], rot) for c, rot, _, _ in following_placements(gc, obj, geo, samples)]
        if placements:
            fast = ct.replay_many(gc, obj, samples, placements, j_close)
            peer = exact_one_at_a_time(gc, obj, samples, placements, j_close)
            same = all((a.holds, a.alignment, a.first) == (b.holds, b.alignment, b.first) and np.array_equal(a.stop, b.stop)
                       for a, b in zip(fast, peer))
            if not same:
                print(f"{oid} {cls}: the batched replay disagrees with the exact one", file=sys.stderr)
                return 1
            fast_s.append(best_of(partial(ct.replay_many, gc, obj, samples, placements, j_close), args.repeats))
            peer_s.append(best_of(partial(exact_one_at_a_time, gc, obj, samples, placements, j_close), args.repeats))
            print(f"{oid:28s} {cls:6s} {plan_s[-1]:7.3f}s {len(placements):10d} {fast_s[-1]:7.3f}s {peer_s[-1]:7.3f}s"
                  f"  {peer_s[-1] / fast_s[-1]:4.1f}x")
        else:
            why = "a power class: no following plans" if palm else "no presentation with a level closure axis"
            print(f"{oid:28s} {cls:6s} {plan_s[-1]:7.3f}s ({why})")
        p.removeBody(loaded.body_id, physicsClientId=cid)
    p.disconnect(cid)
    print(f"plan_approach: median {np.median(plan_s):.3f} s over {len(plan_s)} cases, max {max(plan_s):.3f} s")
    print(f"replay of the table-following placements: {sum(peer_s) / sum(fast_s):.1f}x as fast as the exact "
          f"one-at-a-time peer in all ({sum(fast_s):.2f} s against {sum(peer_s):.2f} s, {len(fast_s)} cases, "
          "same contacts)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
