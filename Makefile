# kinsym: every target installs what it needs into .venv by itself.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
EXT    := $(VENV)/.extension
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0

.PHONY: setup test test-steps figures notebooks derived reproduce lab bench lint clean

# nbval, non-lax: every committed output of an executed cell must be what the
# current code prints (volatile parts sanitized); unexecuted cells only run.
INLINE := module://matplotlib_inline.backend_inline
NBVAL  := $(PY) -m pytest -p no:cacheprovider --nbval --nbval-current-env \
          --nbval-sanitize-with notebooks/nbval_sanitize.cfg notebooks

setup: $(STAMP) $(EXT)

# the editable install builds the C extension (setup.py) in place; EXT
# rebuilds it after its generated source changes (scripts/gen_ckernels.py)
$(STAMP): pyproject.toml constraints.txt setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e ".[test,notebooks,dev,dask]"
	touch $(STAMP) $(EXT)

$(EXT): $(STAMP) $(wildcard kinsym/fourbar/_c*.c)
	for c in $(filter %.c,$^); do m=$$(basename $$c .c); \
	    test -n "$$(find kinsym/fourbar -name "$$m*.so" -newer $$c)" || \
	    { $(PY) -m pip install --quiet --no-deps -e . || exit 1; break; }; done
	touch $(EXT)

test: $(STAMP) $(EXT)
	$(PY) scripts/timed.py test -- $(MAKE) --no-print-directory test-steps

test-steps:
	$(PY) -m ruff check kinsym tests scripts benchmarks
	$(PY) -m pytest -n auto --dist loadfile tests
	MPLBACKEND=$(INLINE) $(NBVAL) || { echo "notebooks: a cell failed or a" \
	    "committed output differs from what the code prints now (after a" \
	    "deliberate change, 'make notebooks' regenerates the outputs)" >&2; \
	    exit 1; }

# every committed picture, from the current code: the README's (docs/*.png,
# docs/design.gif and their manifests docs/figures.json) and every notebook's
# outputs, executed in place in this environment (kernelspec python3, the one
# every Jupyter has). make test fails when either no longer matches the code.
figures: $(STAMP)
	$(PY) scripts/docs_figures.py docs
	$(PY) scripts/notebooks.py

notebooks: figures

# regenerate kinsym/_derived/ (the shipped derivations) from a fresh, proven
# derivation; a test fails while they differ from it
derived: $(STAMP)
	$(PY) scripts/derive_shipped.py
	$(PY) scripts/gen_ckernels.py
	$(MAKE) --no-print-directory $(EXT)

reproduce: $(STAMP) $(EXT)
	$(PY) scripts/timed.py reproduce -- $(PY) scripts/reproduce.py

# the notebooks' python3 kernel is this environment's (Jupyter in a venv
# prefers the venv's kernelspecs)
lab: $(STAMP)
	JUPYTER_PREFER_ENV_PATH=1 $(VENV)/bin/jupyter lab notebooks $$([ "$$(id -u)" = 0 ] && echo --allow-root)

# the engine's goals, then each capability beyond the paper against its own
# (build/BENCHMARKS*.md)
bench: $(STAMP) $(EXT)
	$(PY) benchmarks/run.py
	$(PY) benchmarks/minimax.py
	$(PY) benchmarks/rack.py
	$(PY) benchmarks/tolerance.py

lint: $(STAMP)
	$(PY) -m ruff check kinsym tests scripts benchmarks

clean:
	rm -rf build .pytest_cache .ruff_cache kinsym/__pycache__ tests/__pycache__ $(EXT)
