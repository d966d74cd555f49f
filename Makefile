# The two commands of the README:  make lab  |  make test
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
# The folder make lab serves (make student serves student/).
LAB_ROOT ?= notebooks
# The book's edition (make book EDITION=instructor); the folder make dashboards builds its apps
# from (its dashboard notebooks) and the folder it builds them into, the only one Voila serves.
EDITION ?= student
BOOK_EDITIONS := student instructor
DASHBOARD_ROOT ?= notebooks
APPS_DIR ?= build/apps
# A bad EDITION stops make book with one line (and exit status 2) before anything is built.
ifneq ($(filter book,$(MAKECMDGOALS)),)
ifneq ($(words $(EDITION)) $(filter $(BOOK_EDITIONS),$(EDITION)),1 $(strip $(EDITION)))
$(error make book: EDITION must be student or instructor, not '$(EDITION)')
endif
endif
# JupyterLab refuses to run as root without --allow-root (containers, CI machines).
ALLOW_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)
SANITIZE := tests/nbval_sanitize.cfg
NBVAL  := --nbval --nbval-current-env --nbval-sanitize-with $(SANITIZE) -p no:cacheprovider

.PHONY: lab test test-lib test-notebooks test-browser test-course assignments grade-check student book dashboards benchmarks notebooks clean venv

venv: $(STAMP)

# (Re)install whenever environment.txt or pyproject.toml change. The pins need Python 3.11 to
# 3.13 (numpy 2.4 needs 3.11): checked first, in one line, before anything is installed.
$(STAMP): environment.txt pyproject.toml
	@py=$(BIN)/python; hint="make clean, then make $(or $(MAKECMDGOALS),venv) PYTHON=python3.12 (.venv was made with it)"; \
	if ! test -x $$py; then py="$(PYTHON)"; hint="make $(or $(MAKECMDGOALS),venv) PYTHON=python3.12"; fi; \
	v=$$($$py -c 'import sys; print("Python %d.%d" % sys.version_info[:2])' 2>/dev/null) || v="not found"; \
	case "$$v" in "Python 3.11"|"Python 3.12"|"Python 3.13") ;; *) echo "make: the pinned environment needs \
	Python 3.11, 3.12 or 3.13, but $$py is $$v; pick another interpreter: $$hint" >&2; exit 1;; esac
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip check
	touch $(STAMP)

## make lab: JupyterLab on notebooks/ (LAB_ROOT), loopback only; the URL (with its token) is printed.
# The token is generated here for every start, so neither JUPYTER_TOKEN='' nor a user config
# (c.IdentityProvider.token = '' or c.ServerApp.token = '') can turn it off. JupyterLab prints a
# token it was given as "token=...", so the full URL is printed here.
lab: $(STAMP)
	@token=$$($(BIN)/python -c 'import secrets; print(secrets.token_hex(24))') && test -n "$$token" && \
	echo "make lab: JupyterLab is starting; open http://127.0.0.1:$(PORT)/lab?token=$$token" && \
	exec $(BIN)/jupyter lab --no-browser $(ALLOW_ROOT) --ServerApp.ip=127.0.0.1 --ServerApp.port=$(PORT) \
	  --ServerApp.root_dir=$(LAB_ROOT) --IdentityProvider.token="$$token"

## make test: library tests, then every notebook under strict nbval (stored outputs compared).
# Notebooks run WITHOUT MPLBACKEND=Agg so that the kernel's inline backend emits the PNG figures.
test: test-lib test-notebooks test-course

test-lib: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest tests -p no:cacheprovider

test-notebooks: $(STAMP)
	$(BIN)/python -m pytest $(NBVAL) notebooks

## Only the real-browser tests (JupyterLab, the book, the Voila apps in headless Chromium), with their timing printed.
test-browser: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest tests/test_browser_*.py -p no:cacheprovider -s

## make book: the course book, a static site of every notebook with its stored outputs (Jupyter Book),
## into build/book/html/ (index.html); or EDITION=instructor, with the solutions, into
## build/book/instructor/html/ (the student site is never overwritten by it).
book: $(STAMP)
	$(BIN)/python book/build.py "$(EDITION)"

## make dashboards: notebooks 12 and 13 as Voila apps on 127.0.0.1 with a fresh token (PORT=);
## both URLs are printed. An app is its notebook without the exercises and the derivation, built
## into build/apps/ (APPS_DIR), the only folder served. Code hidden, widgets live; a failing cell
## shows its traceback in the page.
dashboards: $(STAMP)
	@exec $(BIN)/python book/dashboards.py $(PORT) $(DASHBOARD_ROOT) $(APPS_DIR)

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

## Coursework (nbgrader): the notebooks are the instructor sources.
## make assignments: student editions (solutions and hidden tests removed) in build/course/release/npid/.
assignments: $(STAMP)
	$(BIN)/python course/build.py assignments

## make grade-check: autograde the solutions (full marks) and the blank editions (zero);
## writes build/course/grades.json and fails unless every notebook grades as expected.
grade-check: $(STAMP)
	$(BIN)/python course/build.py grade-check

test-course: grade-check

## make student: the student editions in student/ (git-ignored; a notebook already there is kept),
## then JupyterLab on that folder. Do the exercises there: make test never looks at it.
student: $(STAMP)
	$(BIN)/python course/build.py student
	$(MAKE) --no-print-directory lab LAB_ROOT=student
