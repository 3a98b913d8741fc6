# cdra: one entry point for setting up a machine, building, testing and
# benchmarking. `make help` lists the targets. CI (.ci/run) runs exactly
# `make setup` then `make test` on a clean clone.

SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := help
# Steps run in the order listed; each build tool parallelises itself.
.NOTPARALLEL:

# `make BUILD=dir ...` builds elsewhere than build/ (as the help says).
BUILD ?= build
JOBS ?= $(shell nproc)
ABS_BUILD := $(abspath $(BUILD))

# The Python side lives in the checkout's virtual environment, made by
# `make setup` from the python3 on PATH (BASE_PYTHON). Every target, CMake's
# generators and the VM runner use it: its bin/ goes first on PATH.
BASE_PYTHON := $(or $(shell command -v python3),/usr/bin/python3)
VENV := $(abspath .venv)
PYTHON := $(VENV)/bin/python
export VIRTUAL_ENV := $(VENV)
export PATH := $(VENV)/bin:$(PATH)

# Debian 12 packages: declared in tools/setup/debian-packages.txt. Without a
# python3 on PATH (or with Debian's own), add Debian's Python with its headers
# (the nanobind extension) and venv.
APT_PACKAGES := $(shell sed -e 's/\#.*//' tools/setup/debian-packages.txt)
APT_PACKAGES += $(if $(filter-out /usr/bin/%,$(BASE_PYTHON)),,python3 python3-dev python3-venv)

# Setup scripts of other parts, each idempotent, run after the packages
# above. Later issues: append theirs here.
SETUP_HOOKS := $(wildcard tests/vm/setup)

# The Python test suites `make test` runs. Later issues: append theirs.
PYTEST_DIRS := tests/host tests/protocol

# The HIL suite (tests/hil, docs/bus.md): the firmware in three cdra-sim processes of this
# build, on udp_multicast in a private network namespace the tests make and remove, then on
# SocketCAN vcan0 in the VM of tests/vm, in one boot (the sims' clock slowed there).
HIL_SIM := $(ABS_BUILD)/boards/sim/cdra-sim

# `make setup` leaves this stamp; the targets that need the set-up checkout run
# setup first when it is missing or older than a declaration of what setup
# installs (a dependency added to a pyproject.toml installs itself).
SETUP_STAMP := $(VENV)/.cdra-setup
SETUP_INPUTS := tools/setup/debian-packages.txt $(wildcard tools/setup/*.sh) \
  $(wildcard */pyproject.toml) $(SETUP_HOOKS)

.PHONY: help setup demo test build ctest cross pytest hil lint format bench clean

help: ## list the targets
	@grep -E '^[a-z]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/^([a-z]+):.*## /  \1\t/' | expand -t 12

setup: ## install everything on a fresh Debian 12 machine, Python into .venv (idempotent)
	tools/setup/apt-install.sh $(APT_PACKAGES)
	tools/setup/python-install.sh $(BASE_PYTHON) $(VENV)
	for hook in $(SETUP_HOOKS); do "$$hook"; done
	touch $(SETUP_STAMP)

$(SETUP_STAMP): $(SETUP_INPUTS)
	$(MAKE) setup

# The main job: until the calibration session lands, the simulated arm driven
# through the CLI (tools/demo).
demo: $(SETUP_STAMP) ## set up if needed, then drive the simulated arm end to end through the CLI
	$(CMAKE_CONFIGURE)
	cmake --build $(BUILD) --target cdra-sim
	CDRA_SIM=$(HIL_SIM) tools/demo

test: $(SETUP_STAMP) lint build ctest cross pytest hil ## build and run every test; stops at the first failure

# CMake's generators run with the environment's Python.
CMAKE_CONFIGURE = cmake -S . -B $(BUILD) -G Ninja --log-level=WARNING -DPython3_EXECUTABLE=$(PYTHON)

build: $(SETUP_STAMP) ## configure and build the CMake project (core tests, generated headers) in build/
	$(CMAKE_CONFIGURE)
	cmake --build $(BUILD)

ctest: build ## run the C++ tests (GoogleTest) of the CMake build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Needs only the generated arm header from the CMake project, not its tests.
cross: $(SETUP_STAMP) ## the core in float for the Cortex-M4F, run under QEMU against the host's double results
	$(CMAKE_CONFIGURE)
	cmake --build $(BUILD) --target cdra_generated
	$(MAKE) -s -j $(JOBS) -C firmware/targets/cortex_m4 OUT=$(ABS_BUILD)/cortex_m4 GENERATED=$(ABS_BUILD)/generated

# pytest exits 5 when it collects nothing: that is a failure, said out loud.
pytest: $(SETUP_STAMP) ## run the Python tests (bindings, CLI; PYTEST_DIRS)
	@rc=0; $(PYTHON) -m pytest -q $(PYTEST_DIRS) || rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "pytest: no tests collected in $(PYTEST_DIRS)" >&2; fi; \
	exit $$rc

# The VM's SocketCAN run leaves out the scenarios about the plant and the control law (marked
# `plant`; they run on udp_multicast): their bus traffic is the other tests', at ten times the wall
# time under the VM's slowed clock. `make hil HIL_VM_MARKS=` runs every test on SocketCAN too.
HIL_VM_MARKS ?= not plant

hil: build ## HIL tests: the sims on udp_multicast here, then on SocketCAN vcan0 in the VM
	CDRA_SIM=$(HIL_SIM) $(PYTHON) -m pytest -q tests/hil -k "not socketcan"
	CDRA_SIM=$(HIL_SIM) RUN_VCAN_ENV="CDRA_SIM $${RUN_VCAN_ENV:-}" tests/vm/run-vcan --timeout 1500 -- \
	  $(PYTHON) -m pytest -q -p no:cacheprovider tests/hil -k socketcan $(if $(HIL_VM_MARKS),-m "$(HIL_VM_MARKS)")

# The C++ of the repository: every tracked header and source (.clang-format).
CXX_SOURCES = git ls-files -z -- '*.h' '*.cc'

lint: $(SETUP_STAMP) ## check the Python with ruff (lint and format) and the C++ with clang-format
	$(PYTHON) -m ruff check .
	$(PYTHON) -m ruff format --check .
	$(CXX_SOURCES) | xargs -0 clang-format --dry-run --Werror

format: $(SETUP_STAMP) ## reformat the Python with ruff (and its safe fixes) and the C++ with clang-format
	$(PYTHON) -m ruff format .
	$(PYTHON) -m ruff check --fix .
	$(CXX_SOURCES) | xargs -0 clang-format -i

bench: $(SETUP_STAMP) ## time ours against the peers (not part of test); prints a table, writes build/bench.json
	cmake -S bench -B $(BUILD)/bench -G Ninja -DCMAKE_BUILD_TYPE=Release --log-level=WARNING -DPython3_EXECUTABLE=$(PYTHON)
	cmake --build $(BUILD)/bench
	$(PYTHON) bench/run.py --cpp $(BUILD)/bench/cdra_bench --out $(BUILD)/bench.json

clean: ## remove the build directory build/ (the environment .venv stays; `rm -rf .venv` for a new one)
	rm -rf $(BUILD)
