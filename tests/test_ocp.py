"""The walking OCP: gait expansion, problem construction, convergence on both variants."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from parawalk.experiments.paper_comparison import Case, findings, finished_record, summary_markdown
from parawalk.experiments.paper_comparison.runner import _worker
from parawalk.gaits import Gait, ReferenceGait, default_gait_path
from parawalk.gaits.feasibility import gait_feasibility
from parawalk.gaits.reference_gait import MOTIONS, SHIPPED_STAIR_HEIGHTS
from parawalk.ocp import CostWeights, OcpCfg, WalkingProblem, lift, solution_gait
from parawalk.ocp.fddp import openmp_threads, solve
from parawalk.ocp.solve import gait_metrics, solve_gait
from parawalk.robots import DEFAULT_ROBOT, VARIANTS, load
from parawalk.utils.config import from_dict, to_dict


def test_reference_schedule() -> None:
    gait = Gait(speed=0.5, n_steps=8)
    sched = gait.schedule()
    assert gait.n_nodes == 242 and sched.n_nodes == 242
    assert abs(gait.duration - 3.63) < 1e-9
    c = sched.contacts
    assert c.shape == (243, 2) and c[:13].all() and c[-14:].all()
    assert c[13:39, 0].all() and not c[13:39, 1].any()  # right foot swings first
    assert c[39].all() and not c[40:66, 0].any()
    assert [t[1] for t in sched.touchdowns] == [1, 0] * 4
    assert sched.touchdowns[0][0] == 39


def test_stairs_heights() -> None:
    gait = Gait.stairs(0.05, n_steps=4)
    np.testing.assert_allclose(gait.step_heights, [0.05, 0.10, 0.15, 0.15])
    assert gait.single_support_nodes == 33 and abs(gait.final_height - 0.15) < 1e-12
    sched = gait.schedule()
    assert [round(h, 3) for _, _, h in sched.touchdowns] == [0.05, 0.1, 0.15, 0.15]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"speed": 5.0}, "speed"),
        ({"speed": -0.1}, "speed"),
        ({"n_steps": -1}, "n_steps"),
        ({"dt": 0.0}, "dt"),
        ({"first_swing": "middle"}, "first_swing"),
        ({"n_steps": 2, "step_heights": (0.1,)}, "step_heights"),
        ({"n_steps": 2, "step_heights": (0.1, 0.4)}, "step 2 rises 0.3 m"),
        ({"n_steps": 1, "step_heights": (float("nan"),)}, "step_heights"),
    ],
)
def test_bad_gaits(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Gait(**kwargs)


@pytest.mark.parametrize("height", [0.0, -0.5, 0.5])
def test_stairs_go_up_by_at_most_the_highest_stair(height: float) -> None:
    with pytest.raises(ValueError, match="stair height"):
        Gait.stairs(height)


def test_unknown_variant() -> None:
    with pytest.raises(ValueError, match="unknown variant"):
        load(DEFAULT_ROBOT, variant="reduced")


def test_state_weights_zero_on_loops(robots, tiny_gait: Gait) -> None:
    robot = robots("complete")
    wp = WalkingProblem(robot, tiny_gait)
    w = wp.state_weights()
    nv = robot.model.nv
    loop = np.setdiff1d(np.arange(6, nv), robot.serial_v)
    assert loop.size == 36
    assert not w[loop].any() and not w[nv + loop].any()
    assert w[robot.serial_v[3]] == 16.0  # knee importance 4, squared


def test_quasi_static_holds_double_support(robots, tiny_gait: Gait) -> None:
    for variant in VARIANTS:
        wp = WalkingProblem(robots(variant), tiny_gait)
        xs, us = wp.initial_guess()
        model, data = wp.running_models[0], wp.running_models[0].createData()
        model.calc(data, xs[0], us[0])
        # In double support the held pose does not move.
        assert np.abs(data.xnext[wp.model.nq :]).max() < 1e-6, variant


@pytest.mark.parametrize("variant", VARIANTS)
def test_short_walk_converges(variant: str, robots, tiny_gait: Gait) -> None:
    robot = robots(variant)
    gait = dataclasses.replace(tiny_gait, speed=0.4)
    wp = WalkingProblem(robot, gait, CostWeights(com_height=500.0))
    result = solve(wp.problem, wp.initial_guess())
    assert result.converged, result.status()
    assert result.stop <= 1e-3 and result.iterations < 200
    traj = solution_gait(wp, result.xs, result.us)
    assert traj.layout.actuated == tuple(robot.actuated_joints)
    assert traj.layout.feet == tuple(robot.feet_frames)
    metrics = gait_metrics(robot, traj)
    assert metrics["distance"] > 0.05  # it walks forward
    assert metrics["stance_slip"] < 5e-3
    assert metrics["touchdown_tilt"] < np.radians(2.0)
    assert metrics["torque_ratio"] < 1.0
    # Swing feet carry no force; the feet in contact push up.
    assert not traj.forces[~traj.contacts[:-1]].any()
    assert (traj.forces[traj.contacts[:-1]][:, 2] > 0).all()


def test_warm_start_from_solution(robots, tiny_gait: Gait) -> None:
    wp = WalkingProblem(robots("simplified"), tiny_gait)
    first = solve(wp.problem, wp.initial_guess())
    again = solve(wp.problem, (first.xs, first.us))
    # from the optimum FDDP has only the last digits to settle (25 then 10 iterations)
    assert again.converged and again.iterations <= first.iterations // 2
    assert again.cost <= first.cost + 1e-6
    with pytest.raises(ValueError, match="warm start"):
        solve(wp.problem, (first.xs[:-2], first.us))


def test_complete_walk_from_the_lifted_simplified_solution(robots, tiny_gait: Gait) -> None:
    """The lifted simplified solution is a warm start of the complete OCP: it converges in fewer
    iterations than from the quasi-static guess, to a cost within a few per cent."""
    complete = robots("complete")
    base = OcpCfg(variant="complete", gait=tiny_gait, initial_guess="quasi_static")
    cold_gait, cold, _ = solve_gait(base, complete)
    lifted_cfg = dataclasses.replace(base, initial_guess="lifted")
    warm_gait, warm, _ = solve_gait(lifted_cfg, complete)
    assert cold.converged and warm.converged
    assert warm.iterations < cold.iterations
    assert warm.cost == pytest.approx(cold.cost, rel=0.05)
    assert OcpCfg.from_gait(warm_gait) == lifted_cfg
    # FDDP starts at lifted_reg_init from the lifted guess only; a file written before the field
    # existed started at reg_min
    assert warm_gait.metadata["solver"]["reg_init"] == lifted_cfg.lifted_reg_init
    assert cold_gait.metadata["solver"]["reg_init"] == base.reg_min
    del warm_gait.metadata["ocp_cfg"]["lifted_reg_init"]
    assert OcpCfg.from_gait(warm_gait).lifted_reg_init == base.reg_min
    assert (cold_gait.metadata["initial_guess_used"], warm_gait.metadata["initial_guess_used"]) == (
        "quasi_static",
        "lifted",
    )
    # the default, "auto", is the lifted guess for BattoBot's complete model
    auto_gait, auto, summary = solve_gait(dataclasses.replace(base, initial_guess="auto"), complete)
    assert auto_gait.metadata["initial_guess_used"] == "lifted"
    assert auto.iterations == warm.iterations and auto.cost == pytest.approx(warm.cost)
    assert "started from the lifted simplified solution" in summary
    with pytest.raises(ValueError, match="robot 'wallaby' has no simplified model"):
        OcpCfg(robot="wallaby", initial_guess="lifted")
    with pytest.raises(ValueError, match="needs variant 'complete'"):
        OcpCfg(variant="simplified", initial_guess="lifted")


def test_openmp_threads_sets_the_team_of_eigens_products_and_restores_it() -> None:
    """Inside ``openmp_threads(1)`` the OpenMP runtime that Crocoddyl loads gives one thread to
    regions that name no team size (Eigen's products); after the block, the previous setting."""
    import ctypes

    with open("/proc/self/maps") as maps:
        paths = sorted({line.split()[-1] for line in maps if "libgomp" in line})
    if not paths:
        pytest.skip("no OpenMP runtime loaded")
    runtime = ctypes.CDLL(paths[0])
    runtime.omp_set_num_threads(2)
    with openmp_threads(1):
        assert runtime.omp_get_max_threads() == 1
    assert runtime.omp_get_max_threads() == 2


def test_solve_starts_fddp_at_reg_init(robots, tiny_gait: Gait) -> None:
    """``reg_init`` is the regularisation of FDDP's first iteration (default ``reg_min``): after
    it FDDP has moved it by one factor of 10 at most, so the first printed value tells them
    apart."""
    import io

    wp = WalkingProblem(robots("simplified"), tiny_gait)
    first = {}
    for reg_init in (None, 1e-2):
        stream = io.StringIO()
        solve(
            wp.problem,
            wp.initial_guess(),
            max_iter=1,
            reg_init=reg_init,
            verbose=True,
            stream=stream,
        )
        first[reg_init] = float(stream.getvalue().splitlines()[1].split()[5])
    assert first[None] <= 1e-5 and 1e-3 <= first[1e-2] <= 1e-1


def test_a_failed_backward_pass_is_not_converged(robots, tiny_gait: Gait) -> None:
    """FDDP leaves its stopping criterion at 0 when the backward pass fails from the start (seen
    on the complete stairs walks from the quasi-static guess): not a converged solution."""
    wp = WalkingProblem(robots("simplified"), tiny_gait)
    xs, us = wp.initial_guess()
    result = solve(wp.problem, (xs, [np.full_like(u, np.nan) for u in us]))
    assert result.stop == 0.0 and result.iterations == 0
    assert not result.converged


def test_comparison_resumes_finished_cases(tmp_path: Path) -> None:
    from parawalk.utils.io import write_json

    case = Case("reference", "simplified", n_steps=2, max_iter=3)
    (tmp_path / "cases").mkdir()
    gait_file = tmp_path / "cases" / f"{case.name}.npz"
    gait_file.write_bytes(b"solved earlier")
    record = {"case": dataclasses.asdict(case), "name": case.name, "file": str(gait_file)}
    write_json(tmp_path / "cases" / f"{case.name}.json", {**record, "wall_time": 1.0})
    # a finished case is kept as it is, without solving anything
    assert _worker((case, str(tmp_path), None))["wall_time"] == 1.0
    # another case, a failed one, or a record whose gait file is gone is solved again
    assert finished_record(dataclasses.replace(case, max_iter=4), tmp_path) is None
    write_json(tmp_path / "cases" / f"{case.name}.json", {**record, "error": "ValueError: x"})
    assert finished_record(case, tmp_path) is None
    write_json(tmp_path / "cases" / f"{case.name}.json", record)
    gait_file.unlink()
    assert finished_record(case, tmp_path) is None


def _record(
    study: str, variant: str, converged: bool = True, com: float = 0.45, loops=0.0, **case
) -> dict:
    c = Case(study, variant, **case)
    metrics = {"com_height_mean": com, "com_height_max": com + 0.02, "knee_min": 0.6}
    if variant == "complete":
        metrics["closure_residual_max"] = loops
    record = {
        "case": dataclasses.asdict(c),
        "name": c.name,
        "solver": {
            "converged": converged,
            "stop": 1e-4 if converged else 0.5,
            "cost": 1.0,
            "iterations": 10,
            "solve_time": 1.0,
        },
        "metrics": {**metrics, "distance": 1.6, "torque_ratio": 0.5},
        "knee_ratio": [[1.4, 1.4]],
        "knee_torque": [[20.0, 20.0]],
        "motor_peak": [10.0] * 12,
        "motor_limits": [48.0] * 12,
        "costs": {},
    }
    if variant == "simplified":
        record["lifting"] = {"feasible": True, "max_range_excess": 0.0}
    return record


def test_unconverged_cases_are_marked_and_left_out_of_the_findings() -> None:
    records = [
        _record("reference", "complete", com=0.44),
        _record("reference", "simplified", com=0.46),
        _record("com_weight", "complete", com_weight=0.0, com=0.45),
        _record("com_weight", "simplified", com_weight=0.0, com=0.50),
        # an unconverged case with an absurd CoM: shown, marked, never used as a result
        _record("com_weight", "simplified", converged=False, com_weight=10.0, com=9.0),
        # a complete solution whose loops drifted open is not the robot's either
        _record("com_weight", "complete", com_weight=10.0, com=7.0, loops=0.2),
    ]
    text = "\n".join(f.line() for f in findings(records))
    assert "40.0 mm (simplified) vs 10.0 mm (complete)" in text  # 9.0 m is not in the span
    results = {
        "robot": DEFAULT_ROBOT,
        "quick": False,
        "versions": {},
        "wall_time": 1.0,
        "cases": records,
    }
    table = summary_markdown(results, {})
    assert "**no** (stop 5.0e-01)" in table and "| 9.000 |" in table
    assert "**loops open** (0.20)" in table
    assert table.count("| yes |") == 5  # the loops-open case did converge


def test_the_stairs_finding_names_each_valid_climb_by_its_height() -> None:
    unlifted = _record("stairs", "simplified", stair_height=0.05)
    unlifted["lifting"] = {"feasible": False, "max_range_excess": 0.07}
    unlifted["knee_ratio"] = [[2.2, 1.4]]
    records = [
        _record("reference", "complete"),
        _record("reference", "simplified"),
        _record("stairs", "complete", stair_height=0.02),
        _record("stairs", "complete", stair_height=0.05, loops=0.11),  # not the robot's
        _record("stairs", "simplified", stair_height=0.02),
        unlifted,
    ]
    line = next(f.line() for f in findings(records) if f.number == 5)
    assert "complete 0.02 m: 1.40; simplified 0.02 m: 1.40, 0.05 m: 2.20;" in line
    assert "lift onto the linkages except at 0.05 m" in line
    assert "**partly reproduces**" in line  # the complete model did not use a higher ratio


def _starts(com: dict[str, tuple[float, float, float]]) -> list[dict]:
    """The reference walks of both models from the three starts, with the mean CoM heights
    ``com[variant]`` (quasi-static, perturbed, mapped)."""
    records = []
    for variant, heights in com.items():
        other = "simplified" if variant == "complete" else "complete"
        source = Case("reference", other)
        for start, h in zip(("quasi_static", "perturbed", "mapped"), heights, strict=True):
            src = {"source": source} if start == "mapped" else {}
            records.append(_record("reference", variant, com=h, start=start, **src))
    return records


def test_a_difference_within_the_spread_of_the_optima_is_no_finding() -> None:
    """Finding 1 from each start alone, and across the starts: the models' mean CoM heights
    must separate by more than the spread of each model's optima."""
    from parawalk.experiments.paper_comparison.report import setup_findings

    apart = _starts({"complete": (0.440, 0.442, 0.441), "simplified": (0.460, 0.458, 0.462)})
    (sf,) = setup_findings(apart)
    assert sf.setup == "project" and set(sf.by_start) == {"quasi_static", "own_reference", "mapped"}
    (f1,) = sf.across
    assert f1.claims[0].holds and f1.claims[0].numbers()
    assert "0.458 to 0.462 vs complete's + 5 mm 0.445 to 0.447" in f1.measured
    # each start alone finds it; across the starts the spread swallows it
    overlap = _starts({"complete": (0.440, 0.449, 0.452), "simplified": (0.460, 0.455, 0.462)})
    (sf,) = setup_findings(overlap)
    assert all(f[0].claims[0].holds for f in sf.by_start.values())
    assert not sf.across[0].claims[0].holds


def test_ocp_cfg_round_trips_and_rebuilds_the_problem(robots, tiny_gait: Gait) -> None:
    """A configuration with non-default fields survives its file form, and the problem built
    from the copy is the same: as many nodes, the same cost at the initial guess."""
    cfg = OcpCfg(
        variant="simplified",
        gait=dataclasses.replace(tiny_gait, speed=0.3, first_swing=0),
        weights=CostWeights(com_height=250.0, base_q=(0.0, 4.0, 0.0, 40.0, 40.0, 40.0)),
        options=dataclasses.replace(OcpCfg().options, contact_kd=80.0),
        max_iter=3,
        th_stop=1e-4,
    )
    back = from_dict(OcpCfg, json.loads(json.dumps(to_dict(cfg))))
    assert back == cfg
    robot = robots("simplified")
    costs = []
    for c in (cfg, back):
        wp = WalkingProblem.from_cfg(c, robot)
        xs, us = wp.initial_guess()
        costs.append((wp.problem.T, wp.problem.calc(xs, us)))
    assert costs[0] == costs[1] and costs[0][0] == tiny_gait.n_nodes
    with pytest.raises(ValueError, match="unknown variant"):
        OcpCfg(variant="reduced")
    with pytest.raises(ValueError, match="is for"):
        WalkingProblem.from_cfg(cfg, robots("complete"))


def test_an_infeasible_solution_is_marked_in_its_gait(robots, tiny_gait: Gait) -> None:
    """FDDP stopped early: the gait records that it is infeasible, and why."""
    cfg = OcpCfg(variant="simplified", gait=tiny_gait, max_iter=2)
    gait, result, summary = solve_gait(cfg, robots("simplified"))
    assert not result.converged
    mark = gait.metadata["feasibility"]
    assert mark["feasible"] is False and "did not converge" in mark["reasons"][0]
    assert "marked infeasible: FDDP did not converge" in summary
    converged, result, summary = solve_gait(dataclasses.replace(cfg, max_iter=200))
    assert result.converged and converged.metadata["feasibility"] == {
        "feasible": True,
        "reasons": [],
    }
    assert "marked infeasible" not in summary


@pytest.mark.parametrize(
    "metadata, reason",
    [
        ({"solver": {"converged": False, "stop": 0.7, "iterations": 200}}, "did not converge"),
        ({"metrics": {"torque_ratio": 1.68, "peak_torque_actuator": "hip"}}, "168 % of"),
        ({"metrics": {"friction_ok": False, "friction_ratio": 0.9}}, "friction cone"),
        ({"metrics": {"cop_ok": False, "cop_max": 0.07}}, "outside the sole"),
        ({"metrics": {"closure_residual_max": 0.21}}, "loop closures open"),
        ({"feasibility": {"feasible": False, "reasons": ["lifting: ankle out"]}}, "ankle out"),
    ],
)
def test_each_infeasibility_is_named(metadata: dict, reason: str) -> None:
    verdict = gait_feasibility(metadata)
    assert not verdict.feasible and any(reason in r for r in verdict.reasons), verdict


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("motion", [m for m in MOTIONS if m != "stairs"])
def test_the_shipped_walks_are_feasible(variant: str, motion: str) -> None:
    gait = ReferenceGait.load(default_gait_path(variant, motion=motion))
    assert gait_feasibility(gait.metadata).feasible


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("height", SHIPPED_STAIR_HEIGHTS)
def test_the_shipped_climbs_are_feasible_and_of_their_height(variant: str, height: float) -> None:
    gait = ReferenceGait.load(default_gait_path(variant, motion="stairs", stair_height=height))
    assert gait_feasibility(gait.metadata).feasible
    assert gait.metadata["gait"]["step_heights"][0] == pytest.approx(height)


@pytest.mark.parametrize(
    "argv, option",
    [
        (["--gait.n-steps", "0"], "--gait.n-steps"),
        (["--stair-height", "-0.5"], "--stair-height"),
        (["--stair-height", "0.5"], "--stair-height"),
        (
            ["--stair-height", "0.05", "--gait.n-steps", "2", "--gait.step-heights", "0.1", "0.1"],
            "--gait.step-heights",
        ),
        (["--th-stop", "-1"], "th_stop"),
        (["--weights.com-height", "nan"], "weights.com_height"),
        (["--weights.base-q", "1", "2"], "weights.base_q"),
        (["--options.closure-kp", "nan"], "options.closure_kp"),
    ],
)
def test_gait_command_refuses_a_walk_without_steps_or_impossible_stairs(
    argv: list[str], option: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """Refused in one line naming the option, before the robot is loaded or anything written."""
    from parawalk.cli import main

    out = tmp_path / "g.npz"
    assert main(["gait", "--variant", "simplified", *argv, "-o", str(out), "--quiet"]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert "\n" not in err and err.startswith("parawalk gait: error: ") and option in err, err
    assert "battobot/simplified" not in captured.out and not out.exists()


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("base_q", (0.0, 5.0, 0.0, -50.0, 50.0, 50.0)),
        ("base_v", (0.0, 0.0, float("nan"), 3.0, 3.0, 1.0)),
        ("com_height", float("inf")),
    ],
)
def test_cost_weights_refuse_a_bad_entry_naming_the_field(field: str, value: object) -> None:
    """One negative or non-finite entry of a tuple field is enough to refuse it."""
    with pytest.raises(ValueError, match=rf"weights\.{field} must be finite and >= 0"):
        CostWeights(**{field: value})
    CostWeights(**{field: getattr(CostWeights(), field)})  # its default passes


def test_gait_command_checks_its_output_before_solving(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from parawalk.cli import main

    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "g.npz"
    assert main(["gait", "--variant", "simplified", "-o", str(out), "--quiet"]) == 2
    captured = capsys.readouterr()
    assert "is a file, not a folder" in captured.err and "battobot/simplified" not in captured.out


def test_stairs_keep_a_given_timing() -> None:
    """``--stair-height`` uses the stair timing unless the gait's timing is given."""
    from parawalk.ocp.cli import climb

    stairs = climb(Gait(n_steps=2), 0.05)
    assert stairs.step_heights == (0.05, 0.05)
    assert (stairs.single_support_nodes, stairs.double_support_nodes) == (33, 7)
    given = climb(Gait(n_steps=2, single_support_nodes=20), 0.05)
    assert (given.single_support_nodes, given.double_support_nodes) == (20, 7)
    with pytest.raises(ValueError, match="leave out --gait.step-heights"):
        climb(Gait(n_steps=2, step_heights=(0.1, 0.1)), 0.05)


def test_a_lifted_motion_out_of_the_linkages_range_is_marked(robots, tiny_gait: Gait) -> None:
    """The lifted gait carries the lifting's verdict, so the environment refuses it too."""
    simplified, complete = robots("simplified"), robots("complete")
    wp = WalkingProblem(simplified, tiny_gait)
    result = solve(wp.problem, wp.initial_guess())
    walk = solution_gait(wp, result.xs, result.us)
    serial_q = walk.serial_q.copy()
    serial_q[8:, complete.cfg.serial_columns("knee")[0]] = 0.2  # past the knee's dead centre
    lifted = lift(complete, dataclasses.replace(walk, serial_q=serial_q))
    verdict = gait_feasibility(lifted.gait.metadata)
    assert not lifted.feasible and verdict.reasons == lifted.reasons
    assert "out of the linkages' range (first: node 8)" in verdict.reasons[0]


def _examples(text: str) -> list[str]:
    """The code of the ``Example...::`` literal blocks of a docstring, dedented."""
    import textwrap

    blocks, lines = [], text.splitlines()
    for i, line in enumerate(lines):
        if line.strip().startswith("Example") and line.rstrip().endswith("::"):
            block = []
            for follow in lines[i + 1 :]:
                if follow.strip() and not follow.startswith((" ", "\t")):
                    break
                block.append(follow)
            blocks.append(textwrap.dedent("\n".join(block)))
    return blocks


@pytest.mark.parametrize("module", ["parawalk.ocp.actuation", "parawalk.ocp.action_model"])
def test_the_module_examples_run(module: str) -> None:
    """The examples of the modules' docstrings are code that runs, on the names that exist."""
    import importlib

    (example,) = _examples(importlib.import_module(module).__doc__)
    namespace: dict = {}
    exec(compile(example, f"{module} example", "exec"), namespace)
    assert namespace["actuation"].nu == 12


def test_the_dynamics_page_states_the_default_back_ends() -> None:
    """docs/dynamics.md's API table gives each function's default back-end, the code's."""
    import inspect
    import re

    from parawalk.dynamics import constrained_dynamics_derivatives
    from parawalk.ocp import DifferentialActionModelClosedLoopFwdDynamics

    page = (Path(__file__).resolve().parents[1] / "docs" / "dynamics.md").read_text()
    for name, function in (
        ("parawalk.dynamics.constrained_dynamics_derivatives", constrained_dynamics_derivatives),
        (
            "parawalk.ocp.DifferentialActionModelClosedLoopFwdDynamics",
            DifferentialActionModelClosedLoopFwdDynamics,
        ),
    ):
        (documented,) = re.findall(rf"`{re.escape(name)}\([^`]*backend=\"(\w+)\"", page)
        assert documented == inspect.signature(function).parameters["backend"].default, name
