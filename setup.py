"""Build of the compiled part of parawalk: ``parawalk.ocp._native``.

The closed-loop action model, its derivatives and the walking residuals are C++
(``parawalk/ocp/native``), compiled against the Pinocchio, Crocoddyl, Eigen and Boost.Python
headers and libraries that their pip wheels install in ``site-packages/cmeel.prefix``. The
module is built by ``pip install .`` (or ``-e .``) like any extension; everything else is in
``pyproject.toml``.
"""

from __future__ import annotations

import hashlib
import os
import sys
import sysconfig
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


def cmeel_prefix() -> Path:
    """The ``cmeel.prefix`` folder that holds the Pinocchio and Crocoddyl headers."""
    for entry in [*sys.path, sysconfig.get_paths()["purelib"]]:
        prefix = Path(entry) / "cmeel.prefix"
        if all((prefix / "include" / name).is_dir() for name in ("pinocchio", "crocoddyl")):
            if not (prefix / "include" / "eigen3").is_dir():
                raise RuntimeError(
                    f"Eigen's headers are missing from {prefix}: pip install cmeel-eigen"
                )
            return prefix
    raise RuntimeError(
        "the Pinocchio and Crocoddyl headers were not found in any cmeel.prefix on sys.path: "
        "pip install libpinocchio==4.0.0 libcrocoddyl==3.2.1 cmeel-eigen"
    )


PREFIX = cmeel_prefix()
NATIVE = Path("parawalk/ocp/native")
SOURCES = sorted(str(p) for p in NATIVE.glob("*.cpp"))
HEADERS = sorted(str(p) for p in NATIVE.rglob("*.hpp"))

native = Extension(
    "parawalk.ocp._native",
    sources=SOURCES,
    depends=HEADERS,
    # compat/: the Pinocchio 3 header names that Crocoddyl 3.2 includes, for Pinocchio 4
    include_dirs=[
        str(PREFIX / "include"),
        str(PREFIX / "include" / "eigen3"),
        "parawalk/ocp/native/compat",
    ],
    library_dirs=[str(PREFIX / "lib")],
    runtime_library_dirs=[str(PREFIX / "lib")],
    libraries=[
        "crocoddyl",
        "pinocchio_default",
        f"boost_python{sys.version_info[0]}{sys.version_info[1]}",
    ],
    # The compile definitions that the Pinocchio and Crocoddyl CMake targets export; no
    # -march flag: Eigen's alignment must match the wheels' (built for baseline x86-64).
    define_macros=[
        ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
        ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
        ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
        ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
        ("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None),
        ("PINOCCHIO_ENABLE_COMPATIBILITY_WITH_VERSION_2", None),
        ("EIGEN_NO_DEBUG", None),
    ],
    extra_compile_args=["-std=c++17", "-O3", "-g0", "-Wno-deprecated-declarations"],
    language="c++",
)


#: the compiled objects, kept between builds (one folder per compiler set-up)
OBJECTS = Path("build/native")
#: the translation units, longest to compile first (measured on 2 cores), then any other
LONGEST_FIRST = ("closed_loop_action_model.cpp", "closed_loop_dynamics.cpp", "module.cpp")


class ParallelBuildExt(build_ext):
    """``build_ext`` that compiles the extension's translation units on every core, longest
    first (each takes from 12 s to 2.5 min: Pinocchio's and Crocoddyl's templates; setuptools
    compiles them one by one), and keeps the objects in :data:`OBJECTS`: a build recompiles only
    the units whose source, or any header of the module, changed since. So ``python setup.py
    build_ext`` can compile while the dependencies install, and ``pip install -e .`` then only
    links (an editable install builds in a fresh temporary folder every time)."""

    def build_extension(self, ext: Extension) -> None:
        """Build ``ext`` with its sources compiled in parallel threads, then linked."""
        serial = self.compiler.compile

        def parallel(sources: list[str], **kwargs: object) -> list[str]:
            setup_key = repr(
                (
                    self.compiler.compiler_so,
                    kwargs.get("macros"),
                    kwargs.get("include_dirs"),
                    kwargs.get("extra_postargs"),
                    sys.version,
                )
            )
            kwargs["output_dir"] = str(
                OBJECTS / hashlib.sha256(setup_key.encode()).hexdigest()[:16]
            )
            newest_header = max((os.path.getmtime(h) for h in HEADERS), default=0.0)

            def compiled(source: str) -> list[str]:
                (obj,) = self.compiler.object_filenames([source], output_dir=kwargs["output_dir"])
                if os.path.exists(obj) and os.path.getmtime(obj) >= max(
                    os.path.getmtime(source), newest_header
                ):
                    return [obj]
                return serial([source], **kwargs)

            rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
            ordered = sorted(sources, key=lambda s: rank.get(Path(s).name, len(rank)))
            with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
                objects = dict(zip(ordered, pool.map(compiled, ordered), strict=True))
            return [o for source in sources for o in objects[source]]

        self.compiler.compile = parallel
        try:
            super().build_extension(ext)
        finally:
            self.compiler.compile = serial


setup(ext_modules=[native], cmdclass={"build_ext": ParallelBuildExt})
