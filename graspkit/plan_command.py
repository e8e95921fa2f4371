"""The ``graspkit plan`` command (`graspkit.plan` is the pipeline it runs):

    graspkit plan "a tennis ball"
    graspkit plan --json "a steel water bottle about 21 cm tall and 7 cm across"
    printf 'a tennis ball\na stapler\n' | graspkit plan --jsonl
    graspkit plan --simulate --preview grasp.html "a wooden block 5 x 4 x 3 cm"

Flags are checked before any planning (an unwritable ``--preview``, a bad ``--census`` file);
``EXIT_STATUS`` lists the exit statuses.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import plan as core  # looked up at run time, so that tests can swap the Planner
from .cli import whole_number
from .exceptions import GraspkitError

#: the exit status of a plan with no executable grasp (no class can close on the object); 2 is
#: bad input and 3 an internal error on a --jsonl line, so this is 4
NO_GRASP = 4
#: which status a --jsonl run reports when its lines end differently: the worst one
_SEVERITY = {0: 0, NO_GRASP: 1, 2: 2, 3: 3}

EXIT_STATUS = """\
exit status:
  0  a plan with an executable grasp
  2  bad input or usage (an empty description, a bad flag, an unwritable --preview, ...)
  3  --jsonl only: an internal error on some line (that line's object is {"query", "error"})
  4  no executable grasp: no class can close on the object (the plan has no trajectory;
     its trajectory_error says why); the plan is printed all the same, in full with --json
--jsonl prints one JSON object per input line whatever happens (a bad line gets
{"query", "error"}) and goes on; its status is the worst over the lines: 3, then 2,
then 4, else 0."""

def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter  # keep the exit-status table's lines
    parser.epilog = EXIT_STATUS
    parser.add_argument("text", nargs="?", help="the object description or label (omit with --jsonl)")
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print one JSON object")
    out.add_argument("--jsonl", action="store_true", help="one description per line on stdin, one JSON object per line out")
    parser.add_argument("--simulate", action="store_true", help="execute the grasp in pybullet and report the outcome")
    parser.add_argument("--preview", metavar="FILE.html",
                        help="write a meshcat preview of the final grasp (missing parent directories are created; "
                             "the file is checked to be writable before any planning)")
    parser.add_argument("--seed", type=whole_number(0, "seeds"), default=None, help="with --simulate, the trial's seed (default 0)")
    parser.add_argument("--kb", metavar="FILE.csv", help="recall objects from this knowledge base (e.g. one grown with "
                                                          "`graspkit kb add`) instead of data/objects.csv")
    parser.add_argument("--census", metavar="FILE.csv",
                        help="with --simulate, execute the class a success model fitted on this class census predicts "
                             "most likely to hold (notebook 07 writes figures/07_robot_trials_census.csv) instead of "
                             "the most probable class the planner's check passes")


def _writable_file(path: str, what: str) -> None:
    """Refuse, before any planning, an output path that cannot be written: its missing parent
    directories are created and the file opened for appending (which changes no byte of an
    existing file), then whatever the probe created is removed again, so that a run that
    fails later leaves nothing behind (the export creates them again)."""
    import os

    target = Path(path)
    if target.is_dir():
        raise GraspkitError(f"{what} {path}: is a directory, not a file")
    parent = target.parent
    if parent.exists() and not parent.is_dir():
        raise GraspkitError(f"{what} {path}: {parent} is not a directory")
    created = _missing_dirs(target)
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        _remove_dirs(created)
        raise GraspkitError(f"{what} {path}: cannot create its directory {parent} ({exc.strerror or exc})") from None
    existed = target.exists()
    try:
        with open(target, "a", encoding="utf-8"):
            pass
    except OSError as exc:
        raise GraspkitError(f"{what} {path}: cannot be written ({exc.strerror or exc})") from None
    finally:
        if not existed:
            try:
                os.unlink(target)
            except OSError:
                pass
        _remove_dirs(created)


def _missing_dirs(path: Path) -> list[Path]:
    """The directories above ``path`` that do not exist yet, deepest first."""
    return [d for d in (path.parent, *path.parent.parents) if not d.exists()]


def _remove_dirs(dirs) -> None:
    """Remove the (empty) directories a probe created, deepest first."""
    import os

    for d in dirs:
        try:
            os.rmdir(d)
        except OSError:
            pass


def _one(planner: core.Planner, text: str, args: argparse.Namespace) -> core.PlanResult:
    result = planner.plan(text)
    if args.simulate:
        result = core.selected(result, args.census) if args.census else core.checked(result)
        result = core.PlanResult(**{**result.__dict__, "simulation": core.simulate(result, args.seed or 0)})
    return result


def run(args: argparse.Namespace) -> int:
    if args.jsonl == (args.text is not None):
        raise GraspkitError("give one description as TEXT, or --jsonl with descriptions on stdin")
    if args.census and not args.simulate:
        raise GraspkitError("--census chooses the class to execute: it needs --simulate")
    if args.seed is not None and not args.simulate:
        raise GraspkitError("--seed is the trial's seed: it needs --simulate")
    if args.preview and args.jsonl:
        raise GraspkitError("--preview writes one file: give one description as TEXT, not --jsonl")
    if args.preview:
        _writable_file(args.preview, "--preview")
    if args.census:
        core._success_model(args.census)  # a bad census file is reported before any planning
    if args.kb:
        from .kb import load_kb

        planner = core.Planner(kb=load_kb(args.kb))
    else:
        planner = core.Planner()
    if not args.jsonl:
        result = _one(planner, args.text, args)
        print(json.dumps(result.to_json()) if args.json else core.readable(result), flush=True)  # before the preview can fail
        status = _status(result)
        if status and args.json:  # the readable view says so itself
            print(f"graspkit plan: no executable grasp: {core.closure_summary(result.trajectory_error or '', result.hand_dims_cm)}",
                  file=sys.stderr)
        if args.preview:
            from . import viz

            # the executed grasp when simulated, else the planned closure's final pose; with no
            # closure (status 4), the class's open pre-shape beside the object
            angles = (result.simulation or {}).get("grasp_angles_rad") or None
            if angles is None and result.trajectory is None:
                from .hand.presets import class_preset

                angles = class_preset(result.grasp_class).pose(0.0)
                print(f"graspkit plan: --preview {args.preview}: no closure to show; the hand is drawn open "
                      f"in {result.grasp_class}'s pre-shape", file=sys.stderr)
            created = _missing_dirs(Path(args.preview))
            try:
                viz.export_html(args.preview, angles, grasp_class=result.grasp_class, dims_cm=result.hand_dims_cm)
            except (OSError, GraspkitError) as exc:
                _remove_dirs(created)  # a failed preview leaves nothing behind
                detail = (exc.strerror or exc) if isinstance(exc, OSError) else exc
                raise GraspkitError(f"--preview {args.preview}: {detail}") from None
            finally:
                viz.shutdown()
        return status
    status = 0
    from .textio import stdin_lines  # undecodable bytes must not lose the batch
    for lineno, line in enumerate(stdin_lines("plan"), 1):
        text = line.rstrip("\n")
        try:
            result = _one(planner, text, args)
            out, line_status = result.to_json(), _status(result)
            if line_status:
                print(f"graspkit plan: line {lineno}: no executable grasp: "
                      f"{core.closure_summary(result.trajectory_error or '', result.hand_dims_cm)}", file=sys.stderr)
        except GraspkitError as exc:
            print(f"graspkit plan: line {lineno}: {exc}", file=sys.stderr)
            out, line_status = {"query": text, "error": str(exc)}, 2
        except Exception as exc:  # a bug on one line must not lose the lines after it
            msg = f"internal error: {type(exc).__name__}: {exc}"
            print(f"graspkit plan: line {lineno}: {msg}", file=sys.stderr)
            out, line_status = {"query": text, "error": msg}, 3  # 3: a bug, 2: bad input
        status = max(status, line_status, key=_SEVERITY.__getitem__)
        print(json.dumps(out), flush=True)
    return status


def _status(result: core.PlanResult) -> int:
    """0 for a plan with an executable grasp, NO_GRASP for one without a trajectory."""
    return NO_GRASP if result.trajectory is None else 0
