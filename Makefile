# Two commands on a fresh machine: `make book` and `make test`.
# Both create .venv from environment.txt when it is missing, and recreate it
# when environment.txt changed.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
ENV_STAMP := $(VENV)/.environment-installed
PKG_STAMP := $(VENV)/.bva_lib-installed
LINTED := bva_lib tests scripts benchmarks notebooks
EXPLORE_PORT ?= 8866

.PHONY: book pdf test test-fast bench explore lab browser format venv clean help

help:
	@echo "make book   execute every notebook and build the HTML book in _build/html"
	@echo "make book PARAMS=my_tower.yaml   the whole book for another system,"
	@echo "            in _build/params/my_tower/html (the default book is untouched)"
	@echo "make book TOWER=my_tower.yaml   the book with chapter 14's design basis for that"
	@echo "            tower, in _build/towers/my_tower/html"
	@echo "make pdf    the whole book as one PDF, _build/pdf/book.pdf (headless Chromium)"
	@echo "make test   run the whole test suite (style, library, notebooks, book build,"
	@echo "            every page in headless Chromium, installed by apt-get when missing)"
	@echo "make test-fast  ruff check, then the library tests not marked slow (under a"
	@echo "            minute): no notebooks, no book build, no browser"
	@echo "make explore  serve the parameter explorer (Voila) on http://localhost:$(EXPLORE_PORT)/"
	@echo "make lab    JupyterLab on the notebooks, with the project's environment"
	@echo "make bench  time the whole pipeline (notebooks, book, PARAMS rebuild, explorer,"
	@echo "            frequency_response against brute force, site size): _build/bench/bench.json"
	@echo "make format reformat the code with ruff"
	@echo "make clean  remove generated files (the venv stays)"

$(ENV_STAMP): environment.txt
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
		{ echo "make: need Python 3.11 (found $$($(PYTHON) --version)); set PYTHON=..."; exit 1; }
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r environment.txt
	touch $@

$(PKG_STAMP): $(ENV_STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps \
		--no-build-isolation -e .
	# the compiled integrator and harmonic balance, into Numba's cache
	$(BIN)/python -c "from bva_lib.rolling.response import compile_now; compile_now()"
	touch $@

venv: $(PKG_STAMP)

book: $(PKG_STAMP)
	$(BIN)/python scripts/build_book.py $(if $(PARAMS),--params $(PARAMS)) $(if $(TOWER),--tower $(TOWER))

pdf: $(PKG_STAMP) browser
	$(BIN)/python scripts/build_pdf.py

browser:
	@bash scripts/install_chromium.sh

# On both cores: the tests that read a book are one xdist group on one worker, the library
# tests on the other, while two background processes execute the books (tests/conftest.py).
test: $(PKG_STAMP) browser
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)
	$(BIN)/python -m pytest -n 2 --dist loadgroup

# The developer loop: the library tests without those marked slow (pyproject.toml) and
# without the notebook, book, browser and Voila tests. `make test` is still the suite.
# On both cores (pytest-xdist; none of these tests writes to a shared folder), and with a
# fifth of the fuzz examples (the `fast` Hypothesis profile, tests/conftest.py).
FAST_IGNORE := $(addprefix --ignore=tests/,test_notebooks.py test_reference.py test_family_books.py \
	test_browser.py test_voila.py test_params_build.py test_pdf.py)

test-fast: $(PKG_STAMP)
	$(BIN)/ruff check $(LINTED)
	$(BIN)/python -m pytest -n 2 --hypothesis-profile=fast -m "not slow" $(FAST_IGNORE)

explore: $(PKG_STAMP)
	@$(BIN)/python scripts/explore.py --port $(EXPLORE_PORT)

lab: $(PKG_STAMP)
	$(BIN)/jupyter lab --no-browser --ServerApp.ip=127.0.0.1 --ServerApp.allow_root=True \
		--ServerApp.root_dir=notebooks

bench: $(PKG_STAMP)
	$(BIN)/python benchmarks/bench.py

format: $(PKG_STAMP)
	$(BIN)/ruff format $(LINTED)
	$(BIN)/ruff check --fix $(LINTED)

clean:
	rm -rf _build book/executed book/_assets book/_api .pytest_cache
