# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
SITE := $(VENV)/lib/python3.11/site-packages
EXT_TOOL := $(SITE)/bpy/5.0/scripts/addons_core/bl_pkg/cli/blender_ext.py
VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' blender_manifest.toml)
ZIP := dist/simplex_dual-$(VERSION).zip
SOURCES := $(shell find __init__.py __main__.py blender_manifest.toml core operators ui -name '*.py' -o -name '*.toml')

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
