# make run   : set up .venv and run the main demo
# make test  : set up .venv and run the tests
# make bench : benchmarks (prints figures)
# make lint  : ruff + mypy
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test test-slow bench lint venv clean browser-deps

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --upgrade pip
	@$(BIN)/python -m pip install --quiet -e '.[dev,zenoh]' --config-settings editable_mode=compat
	@touch $(STAMP)

run: venv
	@$(BIN)/stp demo

# Headless Chromium for the replay browser test (Debian package; needs root or sudo).
browser-deps:
	@command -v chromium >/dev/null 2>&1 || ( \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO="sudo -n"; fi; \
	  $$SUDO apt-get update -qq && $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null ) \
	  || echo "warning: could not install chromium; browser tests will be skipped"

test: venv browser-deps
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
