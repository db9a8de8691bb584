"""Result files: atomic writes and the records that say how they were made."""

import json
from pathlib import Path

import pytest

from parawalk.utils.io import atomic_open, write_record


def test_a_failed_write_leaves_the_previous_file(tmp_path: Path) -> None:
    path = tmp_path / "result.json"
    path.write_text("previous")
    with pytest.raises(RuntimeError), atomic_open(path) as f:
        f.write("half")
        raise RuntimeError("interrupted")
    assert path.read_text() == "previous"
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


def test_a_record_carries_its_table_commit_and_versions(tmp_path: Path) -> None:
    path = tmp_path / "bench" / "replay.json"
    write_record(path, {"task": "walk", "rows": {"a": 1.5}}, "| a |\n|---|")
    record = json.loads(path.read_text())
    assert record["task"] == "walk" and record["rows"] == {"a": 1.5}
    assert {"parawalk", "mujoco", "numpy"} <= set(record["versions"])
    assert isinstance(record["commit"], str)
    assert path.with_suffix(".md").read_text() == "| a |\n|---|\n"
