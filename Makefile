# Two entry points: `make demo` runs the main job, `make test` runs the tests.
# Each creates or refreshes the virtual environment first.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed

.PHONY: demo test lint venv clean render-deps

# The compiled action model (parawalk/ocp/native, ~4 min to build on 2 cores) is rebuilt when
# its sources change.
NATIVE  = setup.py $(wildcard parawalk/ocp/native/*.cpp parawalk/ocp/native/*.hpp)
BUILD_REQUIRES = "setuptools>=69" "pin==4.0.0" "crocoddyl==3.2.1" "cmeel-eigen==3.4.1"

$(STAMP): pyproject.toml $(NATIVE)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	# A CPU build of torch first, so the training extra does not pull a CUDA build.
	$(PY) -m pip install --quiet "torch==2.13.0" || $(PY) -m pip install --quiet "torch>=2.8"
	# The C++ extension builds against the Pinocchio and Crocoddyl wheels of the environment
	# itself (pyproject's build-system lists the same for an isolated `pip install .`).
	$(PY) -m pip install --quiet $(BUILD_REQUIRES)
	$(PY) -m pip install --quiet --no-build-isolation -e ".[train,dev,warp,ray]"
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/parawalk demo

test: $(STAMP) render-deps
	$(VENV)/bin/ruff check .
	MUJOCO_GL=$${MUJOCO_GL:-$$(ldconfig -p 2>/dev/null | grep -q libOSMesa && echo osmesa || echo egl)} $(PY) -m pytest -q

# Headless rendering (MUJOCO_GL=osmesa) needs Debian's libosmesa6: installed when missing and
# root; otherwise a notice, never a failure (EGL or a display can render instead).
render-deps:
	@if ldconfig -p 2>/dev/null | grep -q libOSMesa; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
		apt-get install -y -qq libosmesa6 >/dev/null 2>&1 || \
		{ apt-get update -qq >/dev/null 2>&1 && apt-get install -y -qq libosmesa6 >/dev/null 2>&1; } || \
		echo "render-deps: could not install libosmesa6; use MUJOCO_GL=egl"; \
	else echo "render-deps: libosmesa6 missing (needs root: apt-get install -y libosmesa6)"; fi

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

clean:
	rm -rf $(VENV) build *.egg-info parawalk/ocp/_native*.so
