# Two entry points: `make demo` runs the main job, `make test` runs the tests.
# Each creates or refreshes the virtual environment first.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed

.PHONY: demo test lint venv clean render-deps

# The compiled action model (parawalk/ocp/native) is rebuilt when its sources change; its
# objects are kept in build/native, so only the changed units recompile.
NATIVE  = setup.py $(wildcard parawalk/ocp/native/*.cpp parawalk/ocp/native/*.hpp)
BUILD_REQUIRES = "setuptools>=69" "pin==4.0.0" "crocoddyl==3.2.1" "cmeel-eigen==3.4.1"
EXTRAS  = train dev warp ray
# the dependencies' modules are byte-compiled when first imported rather than all at install,
# which leaves the cores to the C++ compile running beside
PIP_FAST = --quiet --no-compile

$(STAMP): pyproject.toml $(NATIVE)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	# The C++ extension builds against the Pinocchio and Crocoddyl wheels of the environment
	# itself (pyproject's build-system lists the same for an isolated `pip install .`). It
	# compiles (about 2 minutes on 2 cores) while pip installs the other dependencies: a CPU
	# build of torch first, so that the training extra does not pull a CUDA build.
	$(PY) -m pip install --quiet $(BUILD_REQUIRES)
	$(PY) -c 'import tomllib; p = tomllib.load(open("pyproject.toml", "rb"))["project"]; \
		extras = p["optional-dependencies"]; \
		print("\n".join(p["dependencies"] + [d for e in "$(EXTRAS)".split() for d in extras[e]]))' \
		> $(VENV)/requirements.txt
	$(PY) setup.py --quiet build_ext > $(VENV)/native-build.log 2>&1 & build=$$!; \
	{ $(PY) -m pip install $(PIP_FAST) "torch==2.13.0" || $(PY) -m pip install $(PIP_FAST) "torch>=2.8"; } && \
	$(PY) -m pip install $(PIP_FAST) -r $(VENV)/requirements.txt; installed=$$?; \
	wait $$build || { cat $(VENV)/native-build.log; exit 1; }; exit $$installed
	# only links: the objects are those just compiled
	$(PY) -m pip install --quiet --no-build-isolation --no-deps -e .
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
