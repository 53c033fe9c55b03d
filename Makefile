# Two commands do everything on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench install clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

# The install ends with a 10 ms run of `paper`, which compiles the numba
# kernels into their on-disk cache (about 12 s, once), so that no later run
# pays for it.
$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/pip install --quiet -e ".[test,bench,robots]"
	$(BIN)/quad-drake simulate --scenario_name paper --scenario_text "{duration: 0.01}" \
		--no-figures --no-recording --out $(VENV)/compile-kernels > /dev/null
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/quad-drake simulate --out out

# One pytest worker per core (pytest-xdist); a module's tests stay in one
# worker, so that its module fixtures run once. The slowest twenty are
# listed at the end.
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadscope --durations=20

bench: $(STAMP)
	$(BIN)/quad-drake bench --out out/bench

clean:
	rm -rf out build *.egg-info
