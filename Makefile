# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
SITE := $(VENV)/lib/python3.11/site-packages
EXT_TOOL := $(SITE)/bpy/5.0/scripts/addons_core/bl_pkg/cli/blender_ext.py
VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' blender_manifest.toml)
ZIP := dist/simplex_dual-$(VERSION).zip
SOURCES := $(shell find __init__.py __main__.py blender_manifest.toml core blender batch operators ui -name '*.py' -o -name '*.toml')

.PHONY: venv build demo test test-core lint clean results

venv: $(VENV)/.installed

# The venv links this folder in as the package `simplex_dual`, so `python -m simplex_dual` runs it.
$(VENV)/.installed: requirements.txt
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
	  { echo "Python 3.11 is needed (bpy 5.0.1 is built for it); found $$($(PYTHON) --version)"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	ln -sfn "$(CURDIR)" $(SITE)/simplex_dual
	touch $@

build: $(ZIP)

$(ZIP): $(VENV)/.installed $(SOURCES)
	mkdir -p dist
	$(PY) $(EXT_TOOL) validate .
	$(PY) $(EXT_TOOL) build --source-dir . --output-dir dist

demo: $(ZIP)
	$(PY) tools/demo.py out/demo

# pytest exits 5 when it collected no test: that is a failure here, not a pass.
# Skipped tests print their reason (-rs in pytest.ini).
PYTEST = status=$$?; if [ $$status -eq 5 ]; then echo "pytest collected no tests"; exit 1; fi; exit $$status
test: $(VENV)/.installed
	$(PY) -m pytest -q tests; $(PYTEST)

# The Blender-free layer alone, with Blender's modules made unimportable: proves core/ needs no bpy.
test-core: $(VENV)/.installed
	SIMPLEX_DUAL_NO_BPY=1 $(PY) -m pytest -q -m core tests/core; $(PYTEST)

lint: $(VENV)/.installed
	$(VENV)/bin/ruff check .

clean:
	rm -rf dist out build .pytest_cache

# Table 1, Figure 6 and the timings, regenerated into docs/ (needs ../shared/data/meshes).
results: $(ZIP)
	$(PY) tools/paper_results.py

# The oldest Blender the manifest claims (blender_version_min), in a second venv: its own
# extension tool validates the manifest (with that Blender's tag list); the tests build the
# zip with the running bpy's tool (tests/conftest.py), install it and drive it.
# bpy 4.2 as a module (4.2.0 and 4.2.23 alike) crashes in its C++ exit handlers once a Python
# class stayed registered (SIGSEGV in bpy_class_free, after Python is finalized), so pytest's
# exit status is taken before those run (os._exit).
VENV_MIN := .venv-min
PY_MIN := $(VENV_MIN)/bin/python
BPY_MIN_SERIES = $(shell sed -n 's/^bpy==\([0-9]*\.[0-9]*\).*/\1/p' requirements-min.txt)
SCRIPTS_MIN = $(VENV_MIN)/lib/python3.11/site-packages/bpy/$(BPY_MIN_SERIES)/scripts
PYTEST_MIN = import os, sys, pytest; status = int(pytest.main(sys.argv[1:])); sys.stdout.flush(); os._exit(status)

.PHONY: test-min
$(VENV_MIN)/.installed: requirements.txt requirements-min.txt
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
	  { echo "Python 3.11 is needed (bpy $(BPY_MIN_SERIES) is built for it); found $$($(PYTHON) --version)"; exit 1; }
	$(PYTHON) -m venv $(VENV_MIN)
	grep -v '^bpy==' requirements.txt > $(VENV_MIN)/requirements-rest.txt
	$(PY_MIN) -m pip install --quiet --disable-pip-version-check -r requirements-min.txt -r $(VENV_MIN)/requirements-rest.txt
	touch $@

test-min: $(VENV_MIN)/.installed
	$(PY_MIN) $(SCRIPTS_MIN)/addons_core/bl_pkg/cli/blender_ext.py validate . \
	  --valid-tags $(SCRIPTS_MIN)/modules/_bpy_internal/extensions/tags.py
	$(PY_MIN) -c '$(PYTEST_MIN)' -q tests/blender tests/batch; $(PYTEST)

# Mutation testing (not in CI; docs/mutation.md keeps the score): mutmut over core/ with the
# core tests and over the command line's error paths with the in-process batch tests, one
# worker, in a staging copy under build/mutation (tools/mutate.py says why). About 1.5-2 h here
# (core: about 12,000 mutants at 2.5 per second; refine 9 min, nearest 13, cli 2).
.PHONY: mutate
$(VENV)/.mutation-tools: $(VENV)/.installed requirements-dev.txt
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-dev.txt
	touch $@

mutate: $(VENV)/.mutation-tools
	$(PY) tools/mutate.py --work build/mutation
