# pushpath: two commands do all the set-up on a fresh machine.
#   make reproduce   create .venv from environment.lock (if missing or older), run every notebook
#                    (FORCE=1 reruns all; OVERRIDES="..." writes a run folder under runs/)
#   make test        create .venv likewise, run the test suite
#   make test-fast   the unit tests only (not the `slow` ones), no lint: a quick check while editing
# Extra pip flags for other machines (docs/usage.md, "Other machines"), e.g.
#   make reproduce PIP_FLAGS="--index-url https://my.mirror/simple"

PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.pushpath-installed
PIP_FLAGS ?=
# The lock's torch==2.13.0+cpu is served only by PyTorch's CPU index: the install retries
# with it when the configured indexes lack a pinned wheel.
TORCH_INDEX ?= https://download.pytorch.org/whl/cpu
OVERRIDES ?=
# FORCE=1 reruns every step; RUN=name writes to runs/name/.
FORCE ?=
RUN ?=
# The tests run in pytest-xdist workers, one per core (TEST_WORKERS=0: in one process).
TEST_WORKERS ?= auto
PYTEST := $(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadgroup

.PHONY: setup reproduce sweep sensitivity test test-fast check lint lock clean-venv

setup: $(STAMP)

# The venv is rebuilt whenever environment.lock, pyproject.toml or this file is newer than it.
$(STAMP): environment.lock pyproject.toml Makefile
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps $(PIP_FLAGS) -r environment.lock \
	|| { echo "make: a pinned wheel was not found; retrying with the PyTorch CPU index $(TORCH_INDEX)"; \
	     $(BIN)/python -m pip install --quiet --require-hashes --no-deps $(PIP_FLAGS) \
	         --extra-index-url $(TORCH_INDEX) -r environment.lock; }
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation --editable .
	$(BIN)/python -m ipykernel install --sys-prefix --name pushpath --display-name "Python (pushpath)"
	$(BIN)/python -m pushpath.pipeline.kernel
	$(BIN)/python -m pip check
	touch $@

# No OVERRIDES (and no RUN): the canonical run, which writes results/ and then compares it
# with the committed record. With OVERRIDES: a run folder under runs/, results/ untouched.
reproduce: $(STAMP)
	$(BIN)/pushpath reproduce $(if $(filter 1 yes true,$(FORCE)),--force) $(if $(RUN),--run $(RUN)) $(OVERRIDES)

# The open choices of the comparison (issue 11) as a Hydra multirun (conf/readings.yaml);
# no OVERRIDES: the canonical sweep, which writes results/sweep/. On SLURM:
#   make sweep OVERRIDES=hydra/launcher=slurm
sweep: $(STAMP)
	$(BIN)/pushpath sweep $(OVERRIDES)

# issue 20's step-size and haptic-weight sweeps (docs/usage.md); no OVERRIDES: the
# canonical run, which writes results/sensitivity/.
sensitivity: $(STAMP)
	$(BIN)/pushpath sensitivity $(OVERRIDES)

# pytest exits 5 when it collected no test: make fails on any non-zero exit, so that fails too.
test: $(STAMP)
	$(BIN)/ruff check src tests benchmarks notebooks
	$(BIN)/ruff format --check src tests benchmarks notebooks
	$(PYTEST)

# The fast tier: every test not marked `slow` (notebooks, pybullet grids, long learning runs,
# subprocess pipelines are). No ruff here (`make lint`). Exit 5 (nothing collected) fails too.
test-fast: $(STAMP)
	$(PYTEST) -m "not slow"

check: $(STAMP)
	$(BIN)/pushpath check

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks notebooks
	$(BIN)/ruff format --check src tests benchmarks notebooks

# Re-pin every package (with hashes) from requirements.in; needs a working .venv for pip-tools.
lock: $(STAMP)
	$(BIN)/pip-compile --quiet --generate-hashes --allow-unsafe --strip-extras \
		--no-emit-index-url --no-emit-find-links --output-file environment.lock requirements.in

clean-venv:
	rm -rf $(VENV)
