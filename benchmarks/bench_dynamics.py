"""Time one shooting node of the closed-loop dynamics: calc and calcDiff, in microseconds.

Rows, for each model:

* ``analytical``: the action model with the paper's analytical derivatives (back-end a);
* ``pinocchio``: the same action model with ``computeConstraintDynamicsDerivatives`` (back-end b);
* ``numdiff``: Crocoddyl's ``DifferentialActionModelNumDiff`` of the analytical model (Crocoddyl
  3.2 also differentiates the cost gradient numerically for the Hessians: about (ndx + nu)^2
  calls of calc per calcDiff);
* ``bare pinocchio``: ``constraintDynamics`` and ``computeConstraintDynamicsDerivatives`` alone,
  the floor of what the action model can cost.

Every action model carries the same state and control regularisation costs. Run with::

    .venv/bin/python benchmarks/bench_dynamics.py [--calls 300]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

# One BLAS thread: the matrices of one node are small, and threaded OpenBLAS on a loaded machine
# made the analytical back-end 25 times slower (measured). Must be set before numpy loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import crocoddyl
import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from linkages import humanoid, regularised_model

from parawalk.dynamics import KinematicConstraint
from parawalk.robots import DEFAULT_ROBOT, load


def time_us(fn: Callable[[], None], calls: int) -> float:
    """Median time of one call over ``calls`` calls, in microseconds.

    Each call is timed on its own and the median is kept, so that the preemptions of a shared
    machine do not weigh on the result.
    """
    fn()
    samples = []
    for _ in range(calls):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples) * 1e6


def models() -> dict[str, tuple[pin.Model, list, np.ndarray, list[int]]]:
    """Model name -> (model, constraints, q0, actuated velocity indices)."""
    link = humanoid()
    out = {
        f"random humanoid, knee loop + 2 feet (nv={link.model.nv})": (
            link.model,
            link.constraints,
            link.q0,
            link.actuated,
        )
    }
    robot = load(DEFAULT_ROBOT, variant="complete")
    model = robot.model
    feet = [KinematicConstraint.contact(model, f, q=robot.q0, kd=100.0) for f in robot.feet_frames]
    motors = [model.joints[model.getJointId(n)].idx_v for n in robot.motor_joints]
    loops = list(robot.closures)
    out[f"biped, 6 loops, double support (nv={model.nv})"] = (model, feet + loops, robot.q0, motors)
    out[f"biped, 6 loops, single support (nv={model.nv})"] = (
        model,
        feet[:1] + loops,
        robot.q0,
        motors,
    )
    return out


def bench_model(
    model: pin.Model, constraints: list, q0: np.ndarray, actuated: list[int], calls: int
) -> dict[str, tuple[float, float]]:
    x0 = np.concatenate([q0, np.zeros(model.nv)])
    rng = np.random.default_rng(0)
    x = np.concatenate(
        [
            pin.integrate(model, q0, 0.01 * rng.standard_normal(model.nv)),
            rng.standard_normal(model.nv),
        ]
    )
    u = rng.standard_normal(len(actuated))

    rows: dict[str, tuple[float, float]] = {}
    dams = {
        backend: regularised_model(model, actuated, constraints, x0, 1.0, 1e-3, backend)
        for backend in ("analytical", "pinocchio")
    }
    dams["numdiff"] = crocoddyl.DifferentialActionModelNumDiff(dams["analytical"], False)
    for name, dam in dams.items():
        data = dam.createData()
        dam.calc(data, x, u)
        diff_calls = 3 if name == "numdiff" else calls
        rows[name] = (
            time_us(lambda dam=dam, data=data: dam.calc(data, x, u), calls),
            time_us(lambda dam=dam, data=data: dam.calcDiff(data, x, u), diff_calls),
        )
    dyn = dams["analytical"].dynamics
    ddata = dyn.createData()
    q, v = x[: model.nq], x[model.nq :]
    tau = np.zeros(model.nv)
    tau[actuated] = u

    def bare_forward() -> None:
        pin.constraintDynamics(
            model,
            ddata.pinocchio,
            q,
            v,
            tau,
            dyn.rigid_models,
            ddata.constraint_datas,
            ddata.settings,
        )

    def bare_derivatives() -> None:
        pin.computeConstraintDynamicsDerivatives(
            model, ddata.pinocchio, dyn.rigid_models, ddata.constraint_datas, ddata.settings
        )

    bare_forward()
    rows["bare pinocchio"] = (time_us(bare_forward, calls), time_us(bare_derivatives, calls))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--calls", type=int, default=300, help="timed calls per entry (the median is reported)"
    )
    args = parser.parse_args()
    print("| model | implementation | calc (us) | calcDiff (us) |")
    print("|---|---|---:|---:|")
    for label, spec in models().items():
        for name, (calc, calc_diff) in bench_model(*spec, calls=args.calls).items():
            print(f"| {label} | {name} | {calc:.0f} | {calc_diff:.0f} |", flush=True)


if __name__ == "__main__":
    main()
