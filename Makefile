# The two commands of the README:  make lab  |  make test
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
# JupyterLab refuses to run as root without --allow-root (containers, CI machines).
ALLOW_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)
SANITIZE := tests/nbval_sanitize.cfg
NBVAL  := --nbval --nbval-current-env --nbval-sanitize-with $(SANITIZE) -p no:cacheprovider

.PHONY: lab test test-lib test-notebooks test-browser benchmarks notebooks clean venv

venv: $(STAMP)

# (Re)install whenever environment.txt or pyproject.toml change.
$(STAMP): environment.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip check
	touch $(STAMP)

## make lab: JupyterLab on notebooks/, loopback only; the URL (with its token) is printed.
lab: $(STAMP)
	$(BIN)/jupyter lab --no-browser $(ALLOW_ROOT) --ServerApp.ip=127.0.0.1 --ServerApp.port=$(PORT) \
	  --ServerApp.root_dir=notebooks

## make test: library tests, then every notebook under strict nbval (stored outputs compared).
# Notebooks run WITHOUT MPLBACKEND=Agg so that the kernel's inline backend emits the PNG figures.
test: test-lib test-notebooks

test-lib: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest tests -p no:cacheprovider

test-notebooks: $(STAMP)
	$(BIN)/python -m pytest $(NBVAL) notebooks

## Only the real-browser tests (JupyterLab + headless Chromium), with their timing printed.
test-browser: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest tests/test_browser_*.py -p no:cacheprovider -s

## Re-execute every notebook in place (fresh kernel, pinned environment) to refresh stored outputs.
notebooks: $(STAMP)
	cd notebooks && for nb in [0-9]*.ipynb; do \
	  echo "executing $$nb"; \
	  ../$(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	    --ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.timeout=600 "$$nb" || exit 1; \
	done

benchmarks: $(STAMP)
	for b in benchmarks/bench_*.py; do $(BIN)/python "$$b" || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache
