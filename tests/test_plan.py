"""graspkit plan: description -> matched object -> grasp class -> AR10 joint trajectory."""

import argparse
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from graspkit.plan import Planner, PlanResult
from graspkit.taxonomy import CLASSES

CALCULATOR = ("A scientific calculator with plastic body. It is about fifteen and half centimeters long, "
              "8 centimeters wide and appears to be more than one and half centimeters thick.")


@pytest.fixture(scope="module")
def planner():
    return Planner()


def test_paper_example_end_to_end(planner):
    result = planner.plan(CALCULATOR)
    j = result.to_json()
    assert j["matched"]["id"] == "paper-calculator"
    assert set(j["probabilities"]) == set(CLASSES)
    assert sum(j["probabilities"].values()) == pytest.approx(1, abs=1e-5)
    assert j["grasp_class"] in CLASSES and j["grasp_type"] + "." + j["grasp_dimension"] == j["grasp_class"]
    traj = j["trajectory"]
    assert traj is not None and len(traj["angles_rad"][0]) == 10 and len(traj["servo_targets"][0]) == 10
    assert all(4000 <= s <= 8000 for row in traj["servo_targets"] for s in row)
    json.dumps(j)  # JSON-serializable


def test_bare_labels_work(planner):
    assert planner.plan("a tennis ball").to_json()["matched"]["id"] == "paper-tennis-ball"
    j = planner.plan("a stapler").to_json()
    assert j["label_only"] and "stapler" in j["matched"]["name"].lower()


def test_hand_sized_on_stated_then_acquired_dimensions():
    from graspkit.features import ObjectFeatures
    from graspkit.plan import hand_dimensions

    acquired = ObjectFeatures(a_cm=21.5, b_cm=7.2, c_cm=7.2)
    assert hand_dimensions(ObjectFeatures(), acquired)[0] == (21.5, 7.2, 7.2)
    assert hand_dimensions(ObjectFeatures(a_cm=7.0), acquired)[0] == (7.2, 7.2, 7.0)  # re-sorted
    assert hand_dimensions(ObjectFeatures(a_cm=30, b_cm=9), acquired)[0] == (30, 9, 7.2)
    # the note names the values used, wherever the sort puts them
    assert hand_dimensions(ObjectFeatures(a_cm=0.1), acquired)[1] == (
        "hand sized on 7.2 x 7.2 x 0.1 cm: 0.1 cm as stated, the rest from the acquired object",)
    assert hand_dimensions(ObjectFeatures(a_cm=3, b_cm=2, c_cm=1), acquired)[1] == ("hand sized on 3 x 2 x 1 cm, as stated",)


def test_deterministic(planner):
    a, b = planner.plan(CALCULATOR), planner.plan(CALCULATOR)
    np.testing.assert_array_equal(a.probabilities, b.probabilities)
    np.testing.assert_array_equal(a.trajectory.angles_rad, b.trajectory.angles_rad)


def test_cli_jsonl_keeps_order_and_reports_bad_lines():
    lines = "a tennis ball\n\nA wooden block, 5 by 4 by 3 cm\n"
    out = subprocess.run([sys.executable, "-m", "graspkit", "plan", "--jsonl"], input=lines,
                         capture_output=True, text=True)
    rows = [json.loads(x) for x in out.stdout.splitlines()]
    assert [r["query"] for r in rows] == ["a tennis ball", "", "A wooden block, 5 by 4 by 3 cm"]
    assert "error" in rows[1] and "grasp_class" in rows[2]
    assert out.returncode == 2 and "line 2" in out.stderr


def test_cli_needs_text_or_jsonl():
    out = subprocess.run([sys.executable, "-m", "graspkit", "plan"], capture_output=True, text=True)
    assert out.returncode == 2 and "description" in out.stderr


def test_simulated_plan_is_deterministic_and_reports_an_outcome(planner):
    from graspkit.plan import simulate
    from graspkit.sim import OUTCOMES

    result = planner.plan("a tennis ball")
    first, second = simulate(result, seed=3), simulate(result, seed=3)
    first.pop("wall_time_s"), second.pop("wall_time_s")
    assert first == second and first["outcome"] in OUTCOMES


def test_the_range_warning_lists_every_reason_and_spares_the_papers_objects(planner):
    """The tennis ball is squeezable, outside the knowledge-base sweep, but one of the paper's 10
    objects, which notebook 07 evaluates: no warning. An object outside the sweep for several
    reasons gets all of them."""
    from graspkit.plan import readable, simulate

    ball = planner.plan("a tennis ball")
    sim = simulate(ball)
    assert sim["paper_object"] and "rigid" in sim["outside_evaluated_range"]
    assert "outside what notebook 07 evaluates" not in readable(PlanResult(**{**ball.__dict__, "simulation": sim}))
    bar = planner.plan("a 2 ft long steel bar weighing 3 lb")
    sim = simulate(bar)
    text = readable(PlanResult(**{**bar.__dict__, "simulation": sim}))
    assert not sim["paper_object"] and "longer" in sim["outside_evaluated_range"]
    assert "heavier" in sim["outside_evaluated_range"] and "outside what notebook 07 evaluates" in text


def test_preview_file_written(tmp_path):
    out = tmp_path / "grasp.html"
    run = subprocess.run([sys.executable, "-m", "graspkit", "plan", "--json", "--preview", str(out), "a stapler"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert out.stat().st_size > 10_000 and "three" in out.read_text()[:200_000].lower()


def test_checked_plan_executes_a_class_the_planner_predicts_to_hold(planner):
    from graspkit.plan import checked
    from graspkit.sim.feasibility import check_grasp

    result = checked(planner.plan(CALCULATOR))
    assert check_grasp({**result.acquired.to_dict(), **dict(zip(("a_cm", "b_cm", "c_cm"), result.hand_dims_cm))},
                       result.grasp_class).feasible
    assert result.trajectory is not None and result.trajectory_error is None


def test_when_no_class_passes_the_check_the_plan_says_why(planner):
    from graspkit.plan import checked, readable

    pen = checked(planner.plan("a plastic pen, 14.5 cm long and 9 mm thick, 17 grams"))
    notes = [n for n in pen.notes if "no class to hold" in n]
    assert len(notes) == 1, pen.notes
    assert "fingertips are not predicted to hold it" in notes[0]  # the executed class's failed criterion
    assert f"note: {notes[0]}" in readable(pen)


def test_a_census_trained_success_model_chooses_the_class_to_execute(planner, tmp_path):
    from test_sim_selection import fake_census, uniform_prior

    from graspkit.exceptions import GraspkitError
    from graspkit.kb import load_kb
    from graspkit.plan import selected
    from graspkit.plan_command import add_arguments, run
    from graspkit.sim import selection

    kb = load_kb().set_index("id")
    kb = kb[kb["rigidity"] == "rigid"].head(40)
    census = fake_census(kb, holds="rc.bc", informative_check=False)  # only the class tells success apart
    path = tmp_path / "census.csv"
    selection.design_matrix(census, kb, uniform_prior).assign(success=census["success"]).to_csv(path, index=False)
    result = selected(planner.plan(CALCULATOR), str(path))
    assert result.grasp_class == "rc.bc" and float(result.chosen_by.split()[2]) > 0.9
    assert result.trajectory is not None and result.trajectory_error is None
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    with pytest.raises(GraspkitError, match="needs --simulate"):
        run(parser.parse_args(["--census", str(path), "a tennis ball"]))


def test_the_success_models_choice_says_when_no_class_can_be_planned(planner, monkeypatch):
    import numpy as np

    from graspkit import plan
    from graspkit.sim import feasibility, selection
    from graspkit.sim.feasibility import GraspCheck

    class Flat(selection.SuccessModel):
        def predict_proba(self, X):
            return np.tile([0.5, 0.5], (len(X), 1))

    monkeypatch.setattr(plan, "_success_model", lambda census_csv: Flat())
    result = plan.selected(planner.plan(CALCULATOR), "census.csv")
    assert "can plan no class" not in result.chosen_by
    monkeypatch.setattr(feasibility, "check_grasp", lambda features, c: GraspCheck(c, False, "cannot size it"))
    result = plan.selected(planner.plan(CALCULATOR), "census.csv")
    assert "the hand can plan no class on the believed object" in result.chosen_by


def test_jsonl_goes_on_after_an_internal_error(monkeypatch, capsys):
    from graspkit import plan, plan_command

    class Result:
        trajectory, trajectory_error, hand_dims_cm = object(), None, (1.0, 1.0, 1.0)

        def __init__(self, text):
            self.text = text

        def to_json(self):
            return {"query": self.text, "grasp_class": "rp.b"}

    def one(planner, text, args):
        if text == "bad":
            raise RuntimeError("a bug")
        return Result(text)

    monkeypatch.setattr(plan, "Planner", lambda: None)
    monkeypatch.setattr(plan_command, "_one", one)
    monkeypatch.setattr(sys, "stdin", io.StringIO("first\nbad\nlast\n"))
    args = argparse.Namespace(jsonl=True, text=None, census=None, simulate=False, preview=None, json=True, seed=None,
                              kb=None)
    assert plan_command.run(args) == 3
    out, err = capsys.readouterr()
    rows = [json.loads(x) for x in out.splitlines()]
    assert [r["query"] for r in rows] == ["first", "bad", "last"] and "grasp_class" in rows[2]
    assert rows[1]["error"] == "internal error: RuntimeError: a bug" and "line 2" in err


@pytest.mark.parametrize("argv, words", [
    (["--seed", "3", "a stapler"], "--seed is the trial's seed: it needs --simulate"),
    (["--simulate", "--seed", "-1", "a stapler"], "-1 is too small: seeds must be whole numbers >= 0"),
    (["--jsonl", "--preview", "x.html"], "--preview writes one file"),
    (["--preview", "{tmp}", "a stapler"], "is a directory, not a file"),
    (["--preview", "{tmp}/file.txt/x.html", "a stapler"], "is not a directory"),
    # unwritable: reported before planning, not after a 10 s simulation
    (["--simulate", "--preview", "/proc/version", "a tennis ball"], "--preview /proc/version: cannot be written"),
    (["--simulate", "--preview", "/proc/nope/grasp.html", "a tennis ball"],
     "--preview /proc/nope/grasp.html: cannot create its directory /proc/nope"),
    (["--simulate", "--census", "{tmp}/absent.csv", "a stapler"], "no such file"),
])
def test_cli_flags_are_checked_before_any_planning(tmp_path, argv, words):
    (tmp_path / "file.txt").write_text("not a directory")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    # Planner = None: any planning before the check would end in a traceback
    out = subprocess.run([sys.executable, "-c", "import sys, graspkit.plan as p; p.Planner = None; "
                          "from graspkit.cli import main; sys.exit(main(sys.argv[1:]))", "plan", *argv],
                         capture_output=True, text=True)
    assert out.returncode == 2 and words in out.stderr, out.stderr
    assert "Traceback" not in out.stderr


def test_trajectory_json_names_its_joints(planner):
    from graspkit.hand import JOINT_NAMES

    traj = planner.plan("a stapler").to_json()["trajectory"]
    assert traj["joints"] == list(JOINT_NAMES) and len(traj["servo_targets"][0]) == len(JOINT_NAMES)


def test_plan_recalls_from_a_given_knowledge_base(tmp_path):
    import pandas as pd

    kb = pd.read_csv("data/objects.csv", dtype=str, keep_default_na=False)
    # without the shipped knowledge base's best match for the text (paper-tennis-ball)
    small = kb[kb["id"].isin(["paper-stapler", "yale-ball", "paper-calculator"])]
    small.to_csv(tmp_path / "my_objects.csv", index=False)
    out = subprocess.run([sys.executable, "-m", "graspkit", "plan", "--json", "--kb", str(tmp_path / "my_objects.csv"),
                          "a yellow tennis ball"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["matched"]["id"] == "yale-ball"


def test_what_the_parser_dropped_is_a_note(planner):
    notes = planner.plan("a box 10 m long").notes
    assert any(n.startswith("parser: dropped implausible length '10 m'") for n in notes)



def test_the_readable_plan_says_a_closure_finishes_head_on(planner):
    from dataclasses import replace

    from graspkit.hand import plan_closure
    from graspkit.plan import readable

    result = planner.plan(CALCULATOR)
    rod = replace(result, grasp_class="rp.b", trajectory=plan_closure("rp.b", (14.0, 1.0, 1.0)))
    text = readable(rod)
    assert "head-on finish" in text and "stops at the pads' face-on contact" in text  # 10 mm: below rp.b's range
    assert "closes fully" not in text
    assert "head-on" not in readable(replace(result, trajectory=plan_closure("rp.b", (8.0, 4.0, 1.5))))


def test_the_preview_check_leaves_nothing_behind(tmp_path):
    """The writability probe creates the file's directories and the file, then removes them:
    a run that fails after the check (here: a missing --kb) leaves no trace; an existing file
    keeps its bytes."""
    new = tmp_path / "new" / "sub" / "grasp.html"
    kept = tmp_path / "kept.html"
    kept.write_text("keep me")
    for preview in (new, kept):
        out = subprocess.run([sys.executable, "-m", "graspkit", "plan", "--preview", str(preview), "--kb",
                              str(tmp_path / "absent.csv"), "a stapler"], capture_output=True, text=True)
        assert out.returncode == 2 and "absent.csv" in out.stderr, out.stderr
    assert not (tmp_path / "new").exists() and kept.read_text() == "keep me"


def test_preview_help_says_directories_are_created():
    from graspkit.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    text = " ".join(sub.choices["plan"].format_help().split())
    assert "missing parent directories are created" in text
    assert "4 no executable grasp" in text and "the worst over the lines" in text


BIG_BOX = "a cardboard box 60 x 50 x 40 cm"


def _run_plan(monkeypatch, planner, argv, stdin=None):
    from graspkit import plan, plan_command

    monkeypatch.setattr(plan, "Planner", lambda: planner)  # the module's planner: no reload per run
    if stdin is not None:
        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    parser = argparse.ArgumentParser()
    plan_command.add_arguments(parser)
    return plan_command.run(parser.parse_args(argv))


def test_no_class_can_close_is_a_short_line_and_exit_status_4(planner, monkeypatch, capsys):
    from graspkit.plan import readable
    from graspkit.plan_command import NO_GRASP

    result = planner.plan(BIG_BOX)
    assert result.trajectory is None and len(result.trajectory_error) > 1000  # every class's reason, in --json
    line = next(x for x in readable(result).splitlines() if x.startswith("closure:"))
    assert len(line) < 300, line
    assert "60 x 50 x 40 cm" in line and "wc 85" in line and "--json" in line
    assert NO_GRASP == 4 and _run_plan(monkeypatch, planner, [BIG_BOX]) == 4
    assert _run_plan(monkeypatch, planner, ["--json", BIG_BOX]) == 4
    out, err = capsys.readouterr()
    j = json.loads(out.splitlines()[-1])
    assert j["trajectory"] is None and j["trajectory_error"] == result.trajectory_error  # the full text
    assert "no executable grasp" in err
    assert _run_plan(monkeypatch, planner, ["a tennis ball"]) == 0


def test_a_preview_without_a_grasp_draws_the_open_hand_and_keeps_status_4(planner, monkeypatch, capsys, tmp_path):
    from graspkit import viz
    from graspkit.exceptions import GraspkitError

    out = tmp_path / "sub" / "box.html"
    try:
        assert _run_plan(monkeypatch, planner, ["--preview", str(out), BIG_BOX]) == 4  # was 2: plan_closure raised
    finally:
        viz.shutdown()
    assert out.stat().st_size > 10_000 and "no closure to show" in capsys.readouterr().err

    def broken(*args, **kwargs):
        raise viz.HandError("cannot draw")

    monkeypatch.setattr(viz, "static_html", broken)
    failed = tmp_path / "new" / "deeper" / "box.html"
    with pytest.raises(GraspkitError, match="--preview .*cannot draw"):
        _run_plan(monkeypatch, planner, ["--preview", str(failed), "a tennis ball"])
    assert not (tmp_path / "new").exists()  # a failed export leaves no directories behind


def test_jsonl_no_grasp_lines_stream_on_and_the_worst_status_wins(planner, monkeypatch, capsys):
    assert _run_plan(monkeypatch, planner, ["--jsonl"], f"{BIG_BOX}\na tennis ball\n") == 4
    out, err = capsys.readouterr()
    rows = [json.loads(x) for x in out.splitlines()]
    assert [r["query"] for r in rows] == [BIG_BOX, "a tennis ball"]
    assert rows[0]["trajectory"] is None and rows[1]["trajectory"] is not None
    assert "line 1: no executable grasp" in err
    assert _run_plan(monkeypatch, planner, ["--jsonl"], f"{BIG_BOX}\n\n") == 2  # bad input outranks no grasp
    assert len(capsys.readouterr().out.splitlines()) == 2


def test_a_stated_size_or_mass_the_recalled_object_contradicts_is_noted(planner):
    from graspkit.features import ObjectFeatures
    from graspkit.plan import stated_mismatch

    slab = ObjectFeatures(a_cm=20.0, b_cm=18.0, c_cm=1.5, mass_g=1460.0)
    assert stated_mismatch(ObjectFeatures(a_cm=19.0, mass_g=1000.0), slab) == ()
    assert stated_mismatch(ObjectFeatures(b_cm=1.6), slab) == ()  # near its c: "wide" need not be b
    notes = stated_mismatch(ObjectFeatures(a_cm=60.96, mass_g=400.0), slab)
    assert len(notes) == 2 and "60.96 cm is 3 times" in notes[0] and "400 g is 0.27 times" in notes[1]
    result = planner.plan("a 2 ft long steel bar weighing 3 lb", trajectory=False)
    assert any("the recall may be another object" in n for n in result.notes)
