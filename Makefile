# taskalloc_ros: two-command set-up on a machine with only Python 3.11, cmake and g++.
#   make run        set up (if needed), then the main job
#   make test       set up (if needed), then the guard rails (make lint) and the test suite
#   make test-fast  the edit-test loop: core, operators, algorithms, config (no DDS, no compile)
#   make lint       ruff check + the import-linter contracts of pyproject.toml
# `make setup` is idempotent: stamp files under .venv/.stamps record what is up to date,
# so a second run rebuilds nothing and takes seconds.

SHELL := /bin/bash
.DEFAULT_GOAL := setup

PYTHON      ?= python3.11
VENV        := $(CURDIR)/.venv
VPY         := $(VENV)/bin/python
PIP         := $(VPY) -m pip --disable-pip-version-check
STAMPS      := $(VENV)/.stamps
ROS_PINS    := requirements/ros2-jazzy-pins.txt
ROS_REQS    := requirements/ros2-jazzy.txt
PY_PINS     := requirements/python-pins.txt
CONSTRAINTS := -c $(ROS_PINS) -c $(PY_PINS)
MSG_SRC     := msg_defs
MSG_BUILD   := build/taskalloc_msgs
MSG_FILES   := $(MSG_SRC)/CMakeLists.txt $(MSG_SRC)/package.xml \
               $(wildcard $(MSG_SRC)/msg/*.msg $(MSG_SRC)/srv/*.srv $(MSG_SRC)/action/*.action)

REPLAY_GROUP ?=
MAIN_JOB    ?= $(VENV)/bin/taskalloc run $(if $(REPLAY_GROUP),--replay-group $(REPLAY_GROUP))
BENCH_JOB   ?= $(VENV)/bin/taskalloc bench
PYTEST_ARGS ?= -q --durations=15
LINT_PATHS  := taskalloc_ros test setup.py launch
# No DDS, no numba compile (tests marked `engine` are left out): under a minute.
FAST_TESTS  ?= $(wildcard test/test_core_*.py test/test_config*.py) \
               test/test_evolution_operators.py test/test_evolution_algorithms.py

# DDS hygiene for everything started from here (see taskalloc_ros/ros_env.py;
# test/conftest.py also picks a ROS_DOMAIN_ID of its own for each test run).
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= SYSTEM_DEFAULT
export FASTDDS_DEFAULT_PROFILES_FILE ?= $(CURDIR)/config/fastdds_localhost.xml
export FASTRTPS_DEFAULT_PROFILES_FILE ?= $(FASTDDS_DEFAULT_PROFILES_FILE)

.PHONY: setup prereqs test test-fast lint run bench clean

setup: prereqs $(STAMPS)/editable

# Always checked (cheap): each missing tool is named with the Debian command that installs it.
prereqs:
	@missing=0; \
	if ! command -v $(PYTHON) >/dev/null 2>&1; then \
	  echo "missing: $(PYTHON)  -> sudo apt-get install python3.11 python3.11-venv python3.11-dev"; missing=1; \
	else \
	  if ! $(PYTHON) -c 'import venv, ensurepip' >/dev/null 2>&1; then \
	    echo "missing: venv/ensurepip for $(PYTHON)  -> sudo apt-get install python3.11-venv"; missing=1; fi; \
	  if ! $(PYTHON) -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' >/dev/null 2>&1; then \
	    echo "missing: Python headers (Python.h) for $(PYTHON)  -> sudo apt-get install python3.11-dev"; missing=1; fi; \
	fi; \
	if ! command -v cmake >/dev/null 2>&1; then \
	  echo "missing: cmake  -> sudo apt-get install cmake"; missing=1; fi; \
	if ! command -v g++ >/dev/null 2>&1; then \
	  echo "missing: g++ (C++ compiler)  -> sudo apt-get install g++"; missing=1; fi; \
	if ! command -v cc >/dev/null 2>&1 && ! command -v gcc >/dev/null 2>&1; then \
	  echo "missing: gcc (C compiler)  -> sudo apt-get install gcc"; missing=1; fi; \
	if [ $$missing -ne 0 ]; then echo "Install the missing prerequisites above, then run make again."; exit 1; fi

$(STAMPS)/venv:
	@# prereqs first, even when this target is built directly or in parallel
	@$(MAKE) --no-print-directory prereqs
	$(PYTHON) -m venv $(VENV)
	@mkdir -p $(STAMPS) && touch $@

# ROS 2 Jazzy wheels (runtime + what the interface build needs).
$(STAMPS)/ros: $(STAMPS)/venv $(ROS_PINS) $(ROS_REQS)
	$(PIP) install -q -c $(ROS_PINS) -r $(ROS_REQS)
	@touch $@

# Pinned build tooling, colcon, pytest.
$(STAMPS)/tools: $(STAMPS)/ros $(PY_PINS)
	$(PIP) install -q $(CONSTRAINTS) setuptools wheel colcon-common-extensions pytest
	@touch $@

# The interface package taskalloc_msgs, built with CMake and installed into the venv prefix.
$(STAMPS)/msgs: $(STAMPS)/tools $(MSG_FILES)
	@# numpy headers are needed by the generated Python type support
	$(PIP) install -q $(CONSTRAINTS) numpy
	source $(VENV)/bin/activate && \
	cmake -S $(MSG_SRC) -B $(MSG_BUILD) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(VENV) -DCMAKE_INSTALL_PREFIX=$(VENV) \
	  -DPython3_EXECUTABLE=$(VPY) -DBUILD_TESTING=OFF >/dev/null && \
	cmake --build $(MSG_BUILD) -j$$(nproc) >/dev/null && \
	cmake --install $(MSG_BUILD) >/dev/null
	$(VPY) -c 'from taskalloc_msgs.msg import RobotSensors'
	@touch $@

# The project itself, editable, with its pinned Python dependencies.
$(STAMPS)/editable: $(STAMPS)/msgs setup.py setup.cfg pyproject.toml package.xml $(PY_PINS) Makefile
	$(PIP) install -q $(CONSTRAINTS) --no-build-isolation -e '.[test,ray]'
	@touch $@

# Guard rails (CONTRIBUTING.md): ruff's checks, then the layers (lint-imports reads
# pyproject.toml and analyses this checkout's taskalloc_ros, whatever the venv points at).
lint: setup
	$(VENV)/bin/ruff check $(LINT_PATHS)
	PYTHONPATH=$(CURDIR) $(VENV)/bin/lint-imports --no-cache --no-logo

test: setup lint
	$(VPY) -m pytest $(PYTEST_ARGS) test

test-fast: setup
	$(VPY) -m pytest $(PYTEST_ARGS) -m "not engine" $(FAST_TESTS)

run: setup
	$(MAIN_JOB)

bench: setup
	$(BENCH_JOB)

clean:
	rm -rf $(VENV) build install log .pytest_cache *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
