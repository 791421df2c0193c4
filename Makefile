# make run   : set up .venv, lint the playbooks, run the paper's experiment (report in out/experiment)
# make test  : set up .venv and run the tests
# make bench : benchmarks (prints figures)
# make lint  : ruff + mypy
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
CLUSTER_STAMP := $(VENV)/.installed-cluster
# the main demo: the paper's Section 5 experiment (60 attacks per zone and arm)
RUN_OUT ?= out/experiment
RUN_SEED ?= 0

.PHONY: run test test-slow bench lint venv clean browser-deps

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --upgrade pip
	@$(BIN)/python -m pip install --quiet -e '.[dev,zenoh]' --config-settings editable_mode=compat
	@touch $(STAMP)

run: venv
	@echo "== lint the shipped playbooks"
	@$(BIN)/stp lint playbooks > $(VENV)/lint-playbooks.txt || (cat $(VENV)/lint-playbooks.txt; exit 1)
	@tail -n 1 $(VENV)/lint-playbooks.txt
	@echo "== the paper's experiment: 60 attacks per zone and arm, seed $(RUN_SEED), into $(RUN_OUT)"
	@$(BIN)/stp experiment attacks --attacks 60 --zones 1 2 --seed $(RUN_SEED) --out $(RUN_OUT)

# Ray for the cluster backend's tests (the `cluster` extra)
$(CLUSTER_STAMP): $(STAMP)
	@$(BIN)/python -m pip install --quiet -e '.[dev,zenoh,cluster]' --config-settings editable_mode=compat
	@touch $(CLUSTER_STAMP)

# Headless Chromium for the replay browser test (Debian package; needs root or sudo).
browser-deps:
	@command -v chromium >/dev/null 2>&1 || ( \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO="sudo -n"; fi; \
	  $$SUDO apt-get update -qq && $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null ) \
	  || echo "warning: could not install chromium; browser tests will be skipped"

test: venv $(CLUSTER_STAMP) browser-deps
	@$(BIN)/python -m pytest
	@echo "language tests again with lark's own parser loop (STP_NO_FAST_PARSE=1):"
	@STP_NO_FAST_PARSE=1 $(BIN)/python -m pytest tests/lang -p no:cacheprovider
	@$(BIN)/python -m pytest -m slow

bench: venv
	@$(BIN)/python bench/run.py

lint: venv
	@$(BIN)/ruff check stp tests bench
	@$(BIN)/mypy

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .mypy_cache .ruff_cache
