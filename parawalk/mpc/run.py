"""An MPC episode: the complete robot in MuJoCo walking a task's reference under
:class:`~parawalk.mpc.RecedingHorizon`, with its scores (``parawalk mpc``).

The controller's model is the task's actuation (``TaskCfg.actuation``): the complete
closed-loop model, or the simplified serial model, the baseline a practitioner would build.
The plant is the complete robot (``plant``), or the simplified one. A simplified controller on
the complete robot reads the serial joints of its state and sends its serial torques through
the transmission, ``tau_motor = T^T tau_serial`` with ``T = d q_serial / d q_motor`` at the
current configuration (virtual power, as :mod:`parawalk.gaits.conversion` converts a gait).

The reference is the model's OCP gait (:meth:`parawalk.envs.config.TaskCfg.
gait_files`), lengthened by steady gait cycles to the episode's length and one horizon more
(:func:`parawalk.gaits.extend.extend_gait`), and the walking problem is the gait's own
(:meth:`parawalk.ocp.OcpCfg.from_gait`) with as many steps: the same contact schedule and
costs, node by node. A climb is not lengthened: the episode ends with it, on its stairs.

Each node of the gait is one tick: the plant's state is measured, the window re-solved, and
its first control applied with its Riccati feedback at every physics step of the node
(``MpcCfg.substeps``). The episode ends at ``duration`` or at a fall (the environments'
height and tilt limits). :class:`MpcResult` holds the RL bench's metrics (time up, speed, peak
torque and speed against the envelope, the straightest knee, the loop opening, the envelope's
excess) and the ticks' solve times (median, 95th percentile, largest) with the real-time factor
on this machine.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from parawalk.envs.config import TaskCfg, TerminationCfg
from parawalk.envs.reference import from_gait
from parawalk.envs.rendering import offscreen_renderer, tracking_frame
from parawalk.envs.scene import Stairs
from parawalk.gaits.extend import extend_gait
from parawalk.gaits.reference_gait import ReferenceGait
from parawalk.mpc.controller import MpcCfg, RecedingHorizon
from parawalk.mpc.simulation import TorqueSim
from parawalk.ocp.config import OcpCfg
from parawalk.ocp.problem import WalkingProblem
from parawalk.robots import Robot, Variant, load
from parawalk.utils.checks import check_finite, check_nonnegative, check_positive


@dataclass(frozen=True)
class PushCfg:
    """A push on the base: ``force`` (N, world frame) for ``duration`` s from ``start`` s; its
    impulse is ``force * duration``. A zero force (the default) is no push."""

    #: the force on the base (N, world frame); zero: no push
    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: when the push starts (s from the episode's start)
    start: float = 1.0
    #: how long the push lasts (s)
    duration: float = 0.1

    def __post_init__(self) -> None:
        check_finite("push", force=self.force)
        check_nonnegative("push", start=self.start)
        check_positive("push", duration=self.duration)

    @property
    def pushes(self) -> bool:
        """Whether there is a push (a nonzero force)."""
        return any(self.force)


@dataclass(frozen=True)
class MpcRunCfg:
    """An MPC episode."""

    #: the task whose reference gait is walked (its robot, gait, stairs); its actuation is the
    #: controller's model
    task: TaskCfg = field(default_factory=TaskCfg)
    #: the robot simulated: ``"complete"`` (the default) or ``"simplified"``
    plant: Variant = "complete"
    #: episode length (s), run as the nearest whole number of the gait's nodes (``gait.dt``)
    duration: float = 10.0
    #: the receding horizon
    mpc: MpcCfg = field(default_factory=MpcCfg)
    #: a push on the base (none by default)
    push: PushCfg = field(default_factory=PushCfg)
    #: the model's trunk mass scaled by this factor in the plant only (a model error)
    trunk_mass_scale: float = 1.0

    def __post_init__(self) -> None:
        if not self.duration > 0.0:
            raise ValueError(f"duration must be positive, not {self.duration}")
        if self.task.command.speed_range is not None:
            raise ValueError(
                "MPC walks one reference gait: a commanded-speed task (command.speed_range) "
                "has a library of them; give the task of one speed"
            )
        if (self.task.actuation, self.plant) == ("complete", "simplified"):
            raise ValueError(
                "a complete-model controller has no motors to drive on the simplified robot"
            )
        if self.push.pushes and self.push.start >= self.duration:
            raise ValueError(
                f"push.start {self.push.start} s is after the episode's end ({self.duration} s): "
                "the push would never happen"
            )
        if not self.trunk_mass_scale > 0.0:
            raise ValueError(f"trunk_mass_scale must be positive, not {self.trunk_mass_scale}")


@dataclass
class MpcResult:
    """The scores of an episode (see the module docstring); ``solve_s`` per tick."""

    duration_s: float
    fell: bool
    speed_mps: float
    reference_speed_mps: float
    peak_torque_ratio: float
    peak_speed_ratio: float
    knee_flexion_min_rad: float
    closure_pos_m: float
    envelope_excess_nm: float
    solve_s: list[float]
    wall_s: float
    #: rendered frames (with ``video``), at ``fps``
    frames: list[np.ndarray] = field(default_factory=list)
    fps: float = 0.0

    @property
    def real_time_factor(self) -> float:
        """Simulated time over wall time."""
        return self.duration_s / self.wall_s

    def summary(self) -> dict[str, float | bool]:
        """The scores with the solve times' median, 95th percentile and largest (ms)."""
        solve = np.asarray(self.solve_s) * 1e3
        skip = ("solve_s", "frames", "fps")
        out = {k: v for k, v in dataclasses.asdict(self).items() if k not in skip}
        return out | {
            "solve_median_ms": float(np.median(solve)),
            "solve_p95_ms": float(np.percentile(solve, 95)),
            "solve_max_ms": float(solve.max()),
            "real_time_factor": self.real_time_factor,
        }


def reference(
    task: TaskCfg, robot: Robot, duration: float, extra_nodes: int = 0
) -> tuple[WalkingProblem, list[np.ndarray], list[np.ndarray], ReferenceGait]:
    """The walking problem and reference trajectory (states, controls) of ``task``'s gait on
    ``robot``'s model, lengthened to ``duration`` and ``extra_nodes`` more when it walks on flat
    ground; the gait itself."""
    (path,) = task.gait_files(robot.variant) or (None,)
    if path is None:
        raise ValueError("the task has no reference gait (standing): give a gait file")
    gait = ReferenceGait.load(path)
    cfg = OcpCfg.from_gait(gait)
    if cfg is None:
        raise ValueError(f"{path} records no OCP configuration: MPC needs the gait's problem")
    if not cfg.gait.step_heights:
        gait = extend_gait(gait, robot, duration + extra_nodes * cfg.gait.dt)
    repeats = gait.metadata.get("extension", {}).get("repeats", 0)
    pattern = dataclasses.replace(cfg.gait, n_steps=cfg.gait.n_steps + 2 * repeats)
    problem = WalkingProblem(robot, pattern, cfg.weights, cfg.options)
    n = problem.schedule.n_nodes
    xs = [np.concatenate([q, v]) for q, v in zip(gait.q[: n + 1], gait.v[: n + 1], strict=True)]
    return problem, xs, list(gait.tau[:n]), gait


class _Interface:
    """Between the controller's model and the plant's robot: the identity on one robot; for a
    simplified controller on the complete robot, the serial joints of the state and the
    transmission for the torques."""

    def __init__(self, model: Robot, robot: Robot) -> None:
        self.model, self.robot = model, robot
        self.through = model.variant != robot.variant
        if self.through:
            self._serial_q = robot.q_index(robot.serial_joints)
            self._serial_v = robot.serial_v
            self._nq = robot.model.nq

    def model_state(self, x: np.ndarray) -> np.ndarray:
        """The controller's state of the plant's state ``x``."""
        if not self.through:
            return x
        q, v = x[: self._nq], x[self._nq :]
        return np.concatenate([q[:7], q[self._serial_q], v[:6], v[self._serial_v]])

    def plant_state(self, x: np.ndarray) -> np.ndarray:
        """The plant's state of a state ``x`` of the controller's model: the complete robot's
        closed configuration at the same serial joints (closed-loop inverse kinematics) and
        the velocity of the linkages that moves them as ``x`` does."""
        if not self.through:
            return x
        nq = self.model.model.nq
        q_s, v_s = x[:nq], x[nq:]
        guess = self.robot.q0.copy()
        guess[:7] = q_s[:7]
        q = self.robot.inverse_kinematics(q_s[7:], q_guess=guess)
        v = np.zeros(self.robot.model.nv)
        v[:6], v[self._serial_v] = v_s[:6], v_s[6:]
        v = self.robot.project_velocity(q, v, hold="serial")
        return np.concatenate([q, v])

    def torques(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The plant's actuator torques of the controller's ``u`` at the plant's state ``x``."""
        if not self.through:
            return u
        return self.robot.transmission_jacobian(x[: self._nq]).T @ u


def run_mpc(
    cfg: MpcRunCfg,
    progress: Callable[[float, dict[str, float]], None] | None = None,
    video: tuple[int, int] | None = None,
) -> MpcResult:
    """Run the episode of ``cfg``; ``progress(t, scores)`` is called after every tick; with
    ``video`` (height, width) every other tick is rendered, by a camera following the base."""
    model = load(cfg.task.robot, cfg.task.actuation)
    robot = model if cfg.plant == cfg.task.actuation else load(cfg.task.robot, cfg.plant)
    problem, xs, us, gait = reference(cfg.task, model, cfg.duration, cfg.mpc.horizon)
    dt = problem.gait.dt
    stairs = Stairs.of_reference(from_gait(gait, model)) if problem.gait.step_heights else None
    sim = TorqueSim(robot, dt / cfg.mpc.substeps, stairs)
    plant = _Interface(model, robot)
    if cfg.trunk_mass_scale != 1.0:
        sim.model.body_mass[sim.model.body(robot.cfg.base_body).id] *= cfg.trunk_mass_scale
    mpc = RecedingHorizon(problem, xs, us, cfg.mpc)
    sim.reset(plant.plant_state(xs[0]))
    renderer = None if video is None else offscreen_renderer(sim.model, *video)
    base = sim.model.body(robot.cfg.base_body).id
    frames: list[np.ndarray] = []
    term = TerminationCfg()
    knee = [
        robot.model.joints[robot.joint_id(j)].idx_q
        for link in robot.cfg.singular_linkages
        for j in robot.cfg.per_leg(link.joints[:1])
    ]
    limits, no_load = robot.torque_limits, robot.velocity_limits
    torque = speed = opening = excess = 0.0
    flexion = np.inf
    solve_s: list[float] = []
    start = time.perf_counter()
    ticks = min(int(round(cfg.duration / dt)), len(us))
    fell = False
    for tick in range(ticks):
        if cfg.push.pushes and abs(tick * dt - cfg.push.start) < 0.5 * dt:
            sim.push(np.asarray(cfg.push.force), cfg.push.duration)
        begun = time.perf_counter()
        plan = mpc.tick(plant.model_state(sim.state()))
        solve_s.append(time.perf_counter() - begun)
        for s in range(cfg.mpc.substeps):
            x = sim.state()
            sim.apply(plant.torques(x, plan.control(plant.model_state(x), s / cfg.mpc.substeps)))
            sim.step()
            # the step's sensors: its forces (with this control) and speeds, of one state
            torque = max(torque, float(np.max(np.abs(sim.data.actuator_force) / limits)))
            speed = max(speed, float(np.max(np.abs(sim.motor_speed) / no_load)))
            records = sim.data.sensordata[None, None]
            excess = max(excess, float(sim.envelope.excess(records, sim.sensors)[0]))
        mpc.shift()
        if renderer is not None and tick % 2 == 0:
            frames.append(tracking_frame(renderer, sim.data, base))
        opening = max(opening, sim.loop_opening())
        if knee:
            flexion = min(flexion, float(np.min(robot.qpos_to_q(sim.data.qpos)[knee])))
        if sim.base_height < term.min_base_height or sim.tilt > term.max_tilt:
            fell = True
        if progress is not None:
            progress(sim.data.time, {"x": float(sim.data.qpos[0]), "solve_ms": 1e3 * solve_s[-1]})
        if fell:
            break
    wall = time.perf_counter() - start
    walked = sim.data.time
    ref_x = xs[min(len(solve_s), len(xs) - 1)][0] - xs[0][0]
    return MpcResult(
        duration_s=walked,
        fell=fell,
        speed_mps=float((sim.data.qpos[0] - xs[0][0]) / walked),
        reference_speed_mps=float(ref_x / walked),
        peak_torque_ratio=torque,
        peak_speed_ratio=speed,
        knee_flexion_min_rad=float(flexion),
        closure_pos_m=opening,
        envelope_excess_nm=excess,
        solve_s=solve_s,
        wall_s=wall,
        frames=frames,
        fps=1.0 / (2.0 * dt),
    )
