"""The configuration tree's file form and the robot spec."""

from __future__ import annotations

import dataclasses
import importlib
import json
import pkgutil
from dataclasses import dataclass, field

import pytest

from parawalk.robots import ROBOTS, VARIANTS, load, robot_cfg
from parawalk.robots.spec import Linkage, RobotCfg
from parawalk.utils.config import from_dict, save, to_dict
from parawalk.utils.config import load as load_cfg


@dataclass(frozen=True)
class _Inner:
    gain: float = 1.0
    pair: tuple[float, float] = (0.1, 0.2)


@dataclass
class _Outer:
    name: str = "a"
    steps: int = 3
    rate: float | None = None
    sizes: tuple[int, ...] = (256, 128)
    inner: _Inner = field(default_factory=_Inner)


def _json_round_trip(cfg):
    return from_dict(type(cfg), json.loads(json.dumps(to_dict(cfg))))


def test_nested_config_round_trips_through_json(tmp_path):
    cfg = _Outer(name="b", steps=7, rate=1e-3, sizes=(64,), inner=_Inner(2.5, (0.3, 0.4)))
    assert _json_round_trip(cfg) == cfg
    path = save(cfg, tmp_path / "cfg.json")
    assert load_cfg(_Outer, path) == cfg
    assert from_dict(_Outer, {}) == _Outer()  # left-out fields keep their defaults


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"stepz": 3}, "stepz"),
        ({"inner": {"gian": 1.0}}, "inner.gian"),
        ({"steps": "three"}, "steps"),
        ({"steps": True}, "steps"),
        ({"inner": {"pair": [1.0]}}, "inner.pair"),
        ({"inner": {"gain": "abc"}}, "inner.gain: expected a number"),
        ({"inner": {"gain": False}}, "inner.gain: expected a number"),
        ({"rate": "fast"}, "rate"),
    ],
)
def test_bad_config_data_names_the_option(data, message):
    with pytest.raises(ValueError, match=message.replace(".", r"\.")):
        from_dict(_Outer, data)


def test_unreadable_config_file_names_the_file(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text("{not json")
    with pytest.raises(ValueError, match="broken.json"):
        load_cfg(_Outer, path)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_robot_cfg_round_trips_and_matches_its_model(name):
    cfg = robot_cfg(name)
    assert _json_round_trip(cfg) == cfg
    for variant in VARIANTS:
        if variant not in cfg.variants:
            with pytest.raises(ValueError, match=f"has no {variant} model"):
                load(name, variant)
            continue
        robot = load(name, variant)
        assert robot.cfg is cfg
        assert robot.actuated_joints == cfg.actuated_names(variant)
        assert robot.feet_frames == cfg.feet_frames
        assert robot.mj_model.body(cfg.base_body).id == 1  # the floating base, first body
        for frame in cfg.feet_frames:
            assert robot.model.existFrame(frame)
            assert robot.mj_model.site(frame).id >= 0
    complete = load(name, "complete")
    for link in cfg.linkages:
        for leg in cfg.legs:
            # the closures of a linkage lie across exactly the serial joints it drives and those
            # it crosses (a fully parallel ankle's rods cross the knee)
            spanned = set()
            for closure in complete.closures:
                if closure.name.startswith(f"{leg}_{link.name}_"):
                    spanned |= set(complete.linkage_joints(closure.name))
            assert spanned == {f"{leg}_{j}" for j in (*link.joints, *link.crosses)}


def test_robot_cfg_checks_its_own_consistency():
    base = {
        "name": "toy",
        "base_body": "base",
        "legs": ("left", "right"),
        "foot_frame": "sole",
        "serial_joints": ("hip", "knee"),
        "motors": ("hip", "knee_motor"),
        "ocp_joint_q": (1.0, 1.0),
        "ocp_joint_v": (1.0, 1.0),
    }
    cfg = RobotCfg(**base, linkages=(Linkage("knee", ("knee_motor",), ("knee",), (0.3,)),))
    assert cfg.serial_columns("knee") == [1, 3]
    assert cfg.per_leg(["knee"]) == ["left_knee", "right_knee"]
    assert cfg.linkage_of("knee").dead_centres == (0.3,)
    with pytest.raises(ValueError, match="ocp_joint_q"):
        RobotCfg(**{**base, "ocp_joint_q": (1.0,)})
    with pytest.raises(ValueError, match="ankle"):
        RobotCfg(**base, linkages=(Linkage("foot", ("knee_motor",), ("ankle",)),))
    with pytest.raises(KeyError, match="its linkages: none"):
        RobotCfg(**base).linkage("knee")
    with pytest.raises(ValueError, match="available robots"):
        robot_cfg("no_such_robot")


def _configs() -> list:
    """One non-default instance of every top-level configuration of the package."""
    from parawalk.envs import rewards
    from parawalk.envs.config import RandomizationCfg, SimCfg, TaskCfg
    from parawalk.envs.rewards import RewardsCfg, RewardTermCfg
    from parawalk.gaits.pattern import Gait
    from parawalk.mpc import MpcCfg
    from parawalk.mpc.run import MpcRunCfg, PushCfg
    from parawalk.ocp import CostWeights, ModelOptions, OcpCfg
    from parawalk.training.bench import BenchCfg
    from parawalk.training.config import RunCfg, preset

    task = TaskCfg(
        actuation="simplified",
        gait="walk.npz",
        action_scale=0.1,
        rewards=RewardsCfg(com=RewardTermCfg(rewards.com, "imitation", 0.3, 0.02)),
        sim=SimCfg(timestep=0.0005, closure_solref=(0.001, 0.7)),
        randomization=RandomizationCfg(enabled=True, friction_range=(0.5, 0.9)),
    )
    ocp = OcpCfg(
        variant="simplified",
        gait=Gait.stairs(0.04, n_steps=3, speed=0.3),
        weights=CostWeights(com_height=500.0, base_q=(0.0, 1.0, 2.0, 3.0, 4.0, 5.0)),
        options=ModelOptions(backend="pinocchio", closure_kp=0.0),
        max_iter=7,
    )
    warm = preset("warm")
    return [
        robot_cfg("battobot"),
        task,
        ocp,
        RunCfg(task=task, train=warm),
        BenchCfg(steps=4096, controls=("complete",), task=task, warm=warm),
        MpcRunCfg(
            task=dataclasses.replace(task, actuation="complete", gait="walk.npz"),
            duration=3.0,
            mpc=MpcCfg(horizon=20, max_iter=2, substeps=4),
            push=PushCfg(force=(10.0, 20.0, 0.0), start=0.5, duration=0.2),
            trunk_mass_scale=1.1,
        ),
    ]


def _config_types(cfg, seen: set) -> set:
    seen.add(type(cfg))
    for f in dataclasses.fields(cfg):
        value = getattr(cfg, f.name)
        if dataclasses.is_dataclass(value):
            _config_types(value, seen)
    return seen


@pytest.mark.parametrize("cfg", _configs(), ids=lambda c: type(c).__name__)
def test_every_configuration_round_trips_through_its_file(cfg, tmp_path):
    assert _json_round_trip(cfg) == cfg
    assert load_cfg(type(cfg), save(cfg, tmp_path / "cfg.json")) == cfg


def test_the_round_trip_covers_every_configuration_class():
    import parawalk

    covered: set = set()
    for cfg in _configs():
        _config_types(cfg, covered)
    defined = set()
    for module_info in pkgutil.walk_packages(parawalk.__path__, "parawalk."):
        if module_info.name.endswith(".__main__"):  # importing one runs its program
            continue
        module = importlib.import_module(module_info.name)
        for obj in vars(module).values():
            if (
                isinstance(obj, type)
                and dataclasses.is_dataclass(obj)
                and obj.__name__.endswith("Cfg")
                and obj.__module__ == module.__name__
            ):
                defined.add(obj)
    assert defined <= covered, f"configurations without a round-trip test: {defined - covered}"


def test_a_renamed_field_still_reads_from_older_files() -> None:
    """``TrainCfg.select_variant`` was ``select_robot``: files written before still read, and a
    file that has both names is refused rather than one silently winning."""
    from parawalk.training.config import TrainCfg

    assert from_dict(TrainCfg, {"select_robot": "simplified"}).select_variant == "simplified"
    assert "select_robot" not in to_dict(TrainCfg())
    with pytest.raises(ValueError, match="select_robot and select_variant"):
        from_dict(TrainCfg, {"select_robot": "simplified", "select_variant": "complete"})
