# `make run`: the demo scenario headless; `make test`: the test suite; `make fuzz`: mutated scenarios;
# `make docs`: the documentation site; `make gallery`: docs/gallery.md and its pictures.
# All bootstrap .venv.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-$(shell cat pyproject.toml setup.py | cksum | cut -d' ' -f1)

export SDL_VIDEODRIVER ?= dummy
export SDL_AUDIODRIVER ?= dummy
export MPLBACKEND ?= Agg

.PHONY: run test bench fuzz gallery clean venv docs

# The distribution was called `arena` before (a name taken on PyPI): a venv made then loses it.
# setuptools warns on every editable install that folders in the cwd may shadow the package.
$(STAMP): pyproject.toml setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	-$(BIN)/python -m pip uninstall --quiet --yes arena 2>/dev/null
	PYTHONWARNINGS='ignore:Editable installation:UserWarning' $(BIN)/python -m pip install --quiet -e '.[all]'
	rm -f $(VENV)/.installed-* && touch $@

venv: $(STAMP)

run: $(STAMP)
	mkdir -p out
	$(BIN)/arena run worlds/demo.yaml --out out/demo.json --plot out/demo.png

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

gallery: $(STAMP)
	$(BIN)/arena gallery

# the documentation site (mkdocs.yml): reference pages generated from the schemas, --strict
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true $(BIN)/mkdocs build --strict

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_core.py

# mutated shipped scenarios, each in a child process: counts by outcome, failures by raise site
FUZZ_CASES ?= 10000
FUZZ_JOBS ?= 2
fuzz: $(STAMP)
	$(BIN)/python tests/fuzz/fuzz_scenarios.py --cases $(FUZZ_CASES) --jobs $(FUZZ_JOBS) --out out/fuzz

clean:
	rm -rf $(VENV) out .pytest_cache site dist
