"""Atomic writes and the versions that result files record, so that no result file is ever left
half-written and every one says what made it."""

from __future__ import annotations

import contextlib
import json
import os
import platform
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from importlib import metadata
from pathlib import Path
from typing import IO, Any

#: the third-party packages whose versions a result records (beside parawalk's own)
TRACKED_PACKAGES = (
    "pin",
    "crocoddyl",
    "mujoco",
    "gymnasium",
    "numpy",
    "torch",
    "stable-baselines3",
    "rsl-rl-lib",
)


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file next to ``path`` and rename it over ``path`` on success: a reader
    never sees a half-written file, and a crash leaves the previous version."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private; give it the usual mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_bytes(path: str | Path, payload: bytes) -> None:
    """Write ``payload`` to ``path`` atomically."""
    with atomic_open(path, "wb") as f:
        f.write(payload)


def write_json(path: str | Path, obj: Any, default: Callable[[Any], Any] = str) -> None:
    """Write ``obj`` as indented JSON, atomically; ``default`` converts what JSON cannot hold
    (``float`` keeps numpy scalars numbers)."""
    with atomic_open(path) as f:
        json.dump(obj, f, indent=2, sort_keys=True, default=default)
        f.write("\n")


def check_output_path(path: str | Path, suffix: str, what: str, kind: str) -> Path:
    """``path`` if a ``what`` (a ``kind`` file, ending in ``suffix``) can be written there: it
    has the suffix, is not a folder, and its folder exists or can be made and takes a file (a
    probe file is created there and removed).

    Raises:
        ValueError: naming ``path`` and what is wrong.
    """
    path = Path(path)
    if path.suffix.lower() != suffix:
        raise ValueError(f"{path}: the {what} is {kind}, its name must end in {suffix}")
    if path.is_dir():
        raise ValueError(f"{path} is a folder, not a {what} file")
    folder = next(p for p in path.absolute().parents if p.exists())
    if not folder.is_dir():
        raise ValueError(f"cannot write the {what} {path}: {folder} is a file, not a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=f".{path.stem}.", suffix=".probe"):
            pass
    except OSError as exc:
        raise ValueError(f"cannot write the {what} {path}: {exc.strerror or exc}") from None
    return path


def check_output_dir(path: str | Path, what: str) -> Path:
    """``path`` if the folder of a ``what`` exists or can be made there (it is made).

    Raises:
        ValueError: naming ``path`` and what is wrong (a file in its place or above it, no
            permission).
    """
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise ValueError(f"cannot make the {what} folder {path}: a file is in the way") from None
    except OSError as exc:
        raise ValueError(f"cannot make the {what} folder {path}: {exc.strerror or exc}") from None
    return path


def source_commit() -> str:
    """The source's commit (``git describe --always --dirty``), or ``""`` outside a checkout."""
    try:
        return subprocess.run(
            ["git", "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            check=False,
            cwd=Path(__file__).parent,
        ).stdout.strip()
    except OSError:  # no git
        return ""


def write_record(path: str | Path, record: dict[str, Any], table: str) -> None:
    """Write a benchmark's ``record`` to ``path`` (JSON, with the source's commit and the
    versions added) and its ``table`` beside it (``path`` with ``.md``), each atomically."""
    path = Path(path)
    write_json(path, {**record, "commit": source_commit(), "versions": versions()})
    with atomic_open(path.with_suffix(".md")) as f:
        f.write(table + "\n")


def read_json(path: str | Path, what: str) -> dict[str, Any]:
    """The JSON object at ``path`` (a ``what``: a policy description, a preparation record...);
    a missing, damaged or non-object file is a ``ValueError`` naming the file."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: truncated or damaged {what} ({exc})") from exc
    if not isinstance(data, dict):
        raise ValueError(f"{path}: not a {what} (a JSON object)")
    return data


def versions() -> dict[str, str]:
    """Versions of Python and of the packages that shape the results."""
    from parawalk import __version__

    # the source's own version: an editable install's metadata keeps the one it was built with
    out = {"parawalk": __version__}
    out |= {"python": platform.python_version(), "platform": platform.platform()}
    for name in TRACKED_PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out
