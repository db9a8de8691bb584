"""Solve the walk of an :class:`~parawalk.ocp.OcpCfg` and package it as a reference gait.

:func:`solve_gait` builds the problem, solves it with FDDP (:func:`parawalk.ocp.fddp.solve`)
from the quasi-static guess or from the lifted simplified solution (:func:`lifted_guess`), and
packages the solution as a gait with the physical checks of :func:`gait_metrics` (what
``parawalk gait`` runs).
"""

from __future__ import annotations

import dataclasses
import datetime
from collections.abc import Sequence

import crocoddyl
import numpy as np
import pinocchio as pin

import parawalk
from parawalk.gaits import ReferenceGait
from parawalk.gaits.feasibility import Feasibility, assess
from parawalk.ocp.config import OcpCfg
from parawalk.ocp.export import solution_gait
from parawalk.ocp.fddp import SolveResult, solve
from parawalk.ocp.lifting import lift
from parawalk.ocp.problem import WalkingProblem
from parawalk.robots import Robot, robot_cfg
from parawalk.utils.config import to_dict

#: normal force (N) above which a foot in contact counts in the friction and CoP checks
LOADED = 1.0


def gait_metrics(
    robot: Robot, gait: ReferenceGait, friction_mu: float = 0.7, cop_half_size: float = 0.05
) -> dict[str, float | bool | str]:
    """Physical checks of a walking motion of ``robot``.

    Returns CoM height mean/max/min, the peak torque of each actuator over its limit
    (``torque_ratio``: max over actuators), the largest stance-foot slip between two contact
    nodes (m), the foot speed and tilt at touchdown, the largest tangential/normal force ratio,
    the smallest normal force in contact, the largest CoP distance from the sole centre, and the
    range of the first joint of each linkage with dead centres (``knee_min``, ``knee_max`` on
    the BattoBot: the knee four-bar is singular with the leg extended). The friction and CoP
    checks cover the feet carrying more than ``LOADED`` (1 N): on an unloaded foot both ratios
    are undefined. ``friction_ok`` checks the true cone
    (the OCP imposes a tighter one, see :class:`~parawalk.ocp.CostWeights`); the CoP
    barrier is soft, so ``cop_ok`` allows 5 mm over the sole edge.
    """

    contacts, feet, forces = gait.contacts, gait.feet, gait.forces
    dt = gait.dt
    slip, td_speed, td_tilt = 0.0, 0.0, 0.0
    for i in range(contacts.shape[1]):
        for k in range(1, contacts.shape[0]):
            if contacts[k, i] and contacts[k - 1, i]:
                slip = max(slip, float(np.linalg.norm(feet[k, i, :3] - feet[k - 1, i, :3])))
            elif contacts[k, i] and not contacts[k - 1, i]:
                td_speed = max(
                    td_speed, float(np.linalg.norm(feet[k, i, :3] - feet[k - 1, i, :3]) / dt)
                )
                rot = pin.Quaternion(feet[k, i, 3:]).toRotationMatrix()
                td_tilt = max(td_tilt, float(np.arccos(np.clip(rot[2, 2], -1.0, 1.0))))
    on = contacts[:-1]
    fz_contact = forces[on][:, 2]
    f = forces[on][fz_contact > LOADED]
    fz = f[:, 2]
    ft = np.linalg.norm(f[:, :2], axis=1)
    cop = np.abs(np.stack([-f[:, 4], f[:, 3]], axis=1) / np.maximum(fz, 1e-9)[:, None])
    peak = np.abs(gait.tau).max(axis=0)
    com = gait.com
    ranges = {}
    for link in robot.cfg.singular_linkages:
        joint = gait.serial_q[:, robot.cfg.serial_columns(link.joints[0])]
        ranges[f"{link.name}_min"] = float(joint.min())
        ranges[f"{link.name}_max"] = float(joint.max())
    return {
        "com_height_mean": float(com[:, 2].mean()),
        "com_height_max": float(com[:, 2].max()),
        "com_height_min": float(com[:, 2].min()),
        "torque_ratio": float((peak / robot.torque_limits).max()),
        "peak_torque_actuator": robot.actuated_joints[int(np.argmax(peak / robot.torque_limits))],
        "stance_slip": slip,
        "touchdown_speed": td_speed,
        "touchdown_tilt": td_tilt,
        "friction_ratio": float((ft / np.maximum(fz, 1e-9)).max()) if fz.size else 0.0,
        "friction_ok": bool(fz.size == 0 or (ft <= friction_mu * fz + 1e-6).all()),
        "min_normal_force": float(fz_contact.min()) if fz_contact.size else 0.0,
        "cop_max": float(cop.max()) if cop.size else 0.0,
        "cop_ok": bool(cop.size == 0 or cop.max() <= cop_half_size + 5e-3),
        **ranges,
        "distance": float(com[-1, 0] - com[0, 0]),
    }


def format_summary(robot: Robot, result: SolveResult, metrics: dict, verdict: Feasibility) -> str:
    """A few lines stating convergence, time and the physical checks, and the gait's mark when
    ``verdict`` finds it infeasible."""
    status = "converged" if result.converged else "NOT converged"
    ranges = "".join(
        f"; serial {link.name} in [{metrics[f'{link.name}_min']:.2f}, "
        f"{metrics[f'{link.name}_max']:.2f}] rad"
        for link in robot.cfg.singular_linkages
    )
    return "\n".join(
        [
            f"{robot.name}/{robot.variant}: {status} in {result.iterations} iterations, "
            f"{result.solve_time:.1f} s ({1e3 * result.time_per_iteration:.0f} ms/iter), "
            f"cost {result.cost:.3f}, stop {result.stop:.1e}, gaps {result.feasibility:.1e}",
            f"  walked {metrics['distance']:.3f} m; CoM height mean "
            f"{metrics['com_height_mean']:.3f} m, max {metrics['com_height_max']:.3f} m" + ranges,
            f"  peak torque {100 * metrics['torque_ratio']:.0f} % of its limit "
            f"({metrics['peak_torque_actuator']}); stance slip "
            f"{1e3 * metrics['stance_slip']:.2f} mm; touchdown speed "
            f"{metrics['touchdown_speed']:.3f} m/s, tilt "
            f"{np.degrees(metrics['touchdown_tilt']):.2f} deg",
            f"  friction |ft|/fz max {metrics['friction_ratio']:.2f} (in cone: "
            f"{metrics['friction_ok']}); min normal force {metrics['min_normal_force']:.1f} N; "
            f"CoP max {1e3 * metrics['cop_max']:.1f} mm (in sole: {metrics['cop_ok']})"
            + (
                f"; loop closure residual max {metrics['closure_residual_max']:.1e}"
                if "closure_residual_max" in metrics
                else ""
            ),
            *(
                [f"  marked infeasible: {'; '.join(verdict.reasons)}"]
                if not verdict.feasible
                else []
            ),
        ]
    )


def _liftable(cfg: OcpCfg) -> bool:
    """Whether ``"auto"`` tries the lifted guess: the complete model of a robot that has a
    simplified one."""
    return cfg.variant == "complete" and "simplified" in robot_cfg(cfg.robot).variants


def lifted_guess(cfg: OcpCfg, robot: Robot) -> tuple[Sequence[np.ndarray], Sequence[np.ndarray]]:
    """The complete model's warm start of ``cfg``: the simplified model's solution of the same
    OCP (gait, weights, solver settings) lifted onto ``robot`` (eq. 21).

    Raises:
        ValueError: the simplified OCP did not converge, or its solution leaves the linkages'
            range so that only part of it lifts (the message says where); the quasi-static
            guess is then the one to use.
    """

    simplified = dataclasses.replace(cfg, variant="simplified", initial_guess="quasi_static")
    wp = WalkingProblem.from_cfg(simplified)
    serial = solve(
        wp.problem,
        wp.initial_guess(),
        max_iter=cfg.max_iter,
        th_stop=cfg.th_stop,
        reg_min=cfg.reg_min,
        label="simplified",
    )
    if not serial.converged:
        raise ValueError(
            f"initial_guess 'lifted': the simplified OCP did not converge in {serial.iterations} "
            "iterations; use initial_guess 'quasi_static'"
        )
    lifted = lift(robot, solution_gait(wp, serial.xs, serial.us))
    if lifted.lifted_nodes < lifted.n_intervals:
        raise ValueError(
            f"initial_guess 'lifted': the simplified solution lifts only {lifted.lifted_nodes} of "
            f"{lifted.n_intervals} intervals ({'; '.join(lifted.reasons)}); use initial_guess "
            "'quasi_static'"
        )
    return list(lifted.xs), list(lifted.us)


def solve_gait(
    cfg: OcpCfg,
    robot: Robot | None = None,
    verbose: bool = False,
    command: str = "",
    init: tuple[Sequence[np.ndarray], Sequence[np.ndarray]] | None = None,
    problem: WalkingProblem | None = None,
) -> tuple[ReferenceGait, SolveResult, str]:
    """Build, solve and package the walk of ``cfg``: returns (gait, solver result, summary).

    ``robot`` is ``cfg``'s robot when already loaded, ``problem`` its problem when already
    built (``WalkingProblem.from_cfg(cfg, robot)``); ``init`` a warm start (xs, us), default
    the quasi-static guess; ``command`` is recorded in the metadata (how the file was made).
    The gait's metadata holds the whole configuration (``ocp_cfg``, read back by
    :meth:`OcpCfg.from_gait`), the robot's spec, the solver's status, the cost terms, the
    physical checks of :func:`gait_metrics` and the verdict on them (``feasibility``, see
    :mod:`parawalk.gaits.feasibility`): the environment refuses a gait marked infeasible."""
    wp = WalkingProblem.from_cfg(cfg, robot) if problem is None else problem
    robot = wp.robot
    used, why = ("warm start", "") if init is not None else ("quasi_static", "")
    if init is None and cfg.initial_guess == "lifted":
        init, used = lifted_guess(cfg, robot), "lifted"
    elif init is None and cfg.initial_guess == "auto" and _liftable(cfg):
        try:
            init, used = lifted_guess(cfg, robot), "lifted"
        except ValueError as error:  # the simplified walk did not converge or lift
            why = str(error)
    reg_init = cfg.lifted_reg_init if used == "lifted" else cfg.reg_min
    result = solve(
        wp.problem,
        init or wp.initial_guess(),
        max_iter=cfg.max_iter,
        th_stop=cfg.th_stop,
        reg_min=cfg.reg_min,
        reg_init=reg_init,
        verbose=verbose,
        label=robot.variant,
    )
    gait = solution_gait(wp, result.xs, result.us)
    metrics = gait_metrics(robot, gait, cfg.weights.friction_mu, cfg.weights.cop_half_size)
    if robot.closures:
        metrics["closure_residual_max"] = float(
            max(np.abs(robot.closure_residual(q)).max() for q in gait.q)
        )
    gait.metadata.update(
        {
            "ocp_cfg": to_dict(cfg),
            "solver": {
                **result.status(),
                "th_stop": cfg.th_stop,
                "reg_min": cfg.reg_min,
                "reg_init": reg_init,
                "max_iter": cfg.max_iter,
            },
            "iterations": result.iterations,
            "cost": result.cost,
            "initial_guess_used": used,
            **({"initial_guess_fallback": why} if why else {}),
            "metrics": metrics,
            "package_version": parawalk.__version__,
            "versions": {
                "pinocchio": pin.__version__,
                "crocoddyl": crocoddyl.__version__,
                "numpy": np.__version__,
            },
            "created_at": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "command": command,
        }
    )
    verdict = assess(gait.metadata)
    gait.metadata["feasibility"] = verdict.to_metadata()
    start = {"lifted": "the lifted simplified solution", "quasi_static": "the quasi-static guess"}
    started = f"  started from {start.get(used, 'the given warm start')}" + (
        f" (no lifted guess: {why})" if why else ""
    )
    return gait, result, format_summary(robot, result, metrics, verdict) + "\n" + started
