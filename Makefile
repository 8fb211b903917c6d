# hopsim: `make run` runs the default scenario, `make test` the test suite.
# Both create .venv (if missing) and install hopsim with its dependencies first.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
SCENARIO ?= slip-stable

.PHONY: run test bench fuzz lint clean

# the stamp names the checkout the editable install points to: a .venv copied
# along with a checkout (or a moved one) would import the other checkout's code
ifneq ($(shell cat $(STAMP) 2>/dev/null),$(CURDIR))
$(shell rm -f $(STAMP))
endif

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	echo '$(CURDIR)' > $(STAMP)

run: $(STAMP)
	$(BIN)/hopsim run $(SCENARIO)

# one pytest worker per core; a test file stays on one worker, so the kernels
# its module fixtures compile are compiled once (the cache shares them across
# workers and runs)
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadfile --durations=15

bench: $(STAMP)
	$(BIN)/python bench/bench_return_map.py
	$(BIN)/python bench/bench_family.py
	$(BIN)/python bench/bench_sweep.py
	$(BIN)/python bench/bench_hyon_emura.py
	$(BIN)/python bench/bench_monopod_map.py
	$(BIN)/python bench/bench_aslip_map.py
	$(BIN)/python bench/bench_orbit_optimisation.py
	$(BIN)/python bench/bench_cold_start.py

# the long fuzz profile (issue 13): >= 10 000 draws per model, counts in bench/results/fuzz.json
fuzz: $(STAMP)
	$(BIN)/python bench/fuzz.py

lint: $(STAMP)
	$(BIN)/ruff format --check hopsim tests bench
	$(BIN)/ruff check hopsim tests bench

clean:
	rm -rf $(VENV) reports .pytest_cache
