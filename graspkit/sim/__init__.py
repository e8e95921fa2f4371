"""Simulated grasp execution in pybullet: the project's ground truth for execution.

    from graspkit.kb import load_kb
    from graspkit.sim import TrialSpec, run_trial, run_trials
    row = load_kb().set_index("id").loc["paper-wood-piece"]
    out = run_trial(TrialSpec.from_features("paper-wood-piece", row, "rc.bc", seed=0))
    out.outcome  # "success" or a failure reason from FAILURE_REASONS

Modules: `objects` (primitives, mass, friction table), `scene` (the DIRECT world), `approach`,
`placement` and `planning` (where the object sits in the hand, how it rests on the table, how
the wrist approaches), `contacts` (the closure replayed against the object: where each finger
meets it and whether that holds), `follow` (a pinch whose wrist sinks as the fingers curl, for objects too
thin for a fixed wrist), `trial` and `motion` (the state machine and its running state),
`records` (specs and outcomes), `batch` (parallel trials with joblib, KB sweeps), `hands` /
`ar10` / `gripper` (the hands a trial can drive), `feasibility` (the planner's check of a class
before it runs, `graspkit plan --simulate`), `selection` (a success model learned from the
class census, `--census`), `render` (pictures), `study` (the robot-trial experiments of
notebook 07).
"""

from .batch import Sweep, eligibility, eligible_objects, outcomes_frame, run_trials, sweep_kb, sweep_specs
from .objects import FRICTION_BY_MATERIAL, TEXTURE_FACTOR, InvalidObjectError, SimObject, make_object
from .records import FAILURE_REASONS, OUTCOMES, PHASES, Trace, TrialOutcome, TrialParams, TrialSpec
from .scene import PhysicsParams
from .trial import run_trial

__all__ = [
    "FAILURE_REASONS", "FRICTION_BY_MATERIAL", "OUTCOMES", "PHASES", "TEXTURE_FACTOR", "InvalidObjectError",
    "PhysicsParams", "SimObject", "Sweep", "Trace", "TrialOutcome", "TrialParams", "TrialSpec", "eligibility",
    "eligible_objects", "make_object", "outcomes_frame", "run_trial", "run_trials", "sweep_kb", "sweep_specs",
]
