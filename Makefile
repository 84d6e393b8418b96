# Two commands set everything up on a fresh Debian machine:
#   make demo   - install (system libraries + virtual environment) and run the thesis scenarios
#   make test   - install and run the whole test suite
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.installed

.PHONY: setup system-deps demo test bench bench-smoke lint clean gallery

setup: $(STAMP)

# open3d needs libGL, libgomp and libusb at import time; Debian's slim images lack them,
# and Debian's own python3 needs python3-venv for `python3 -m venv`. chromium: the studio's
# browser tests drive Debian's chromium (tests/studio; never `playwright install`).
system-deps:
	@missing=""; \
	for lib in libgl1 libgomp1 libglib2.0-0 libusb-1.0-0 chromium; do \
	  dpkg -s $$lib >/dev/null 2>&1 || missing="$$missing $$lib"; \
	done; \
	$(PYTHON) -c "import ensurepip, venv" >/dev/null 2>&1 || missing="$$missing python3-venv"; \
	if [ -n "$$missing" ]; then \
	  echo "installing system libraries:$$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && $$SUDO apt-get install -y -qq $$missing; \
	fi

$(STAMP): pyproject.toml
	$(MAKE) system-deps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[all,dev]'
	touch $(STAMP)

demo: setup
	$(BIN)/secplan demo

# the pictures of docs/gallery/ (README), made by the commands they illustrate
gallery: setup
	$(BIN)/python docs/gallery.py

test: setup
	$(BIN)/ruff check .
	$(BIN)/python tools/lint_imports.py
	$(BIN)/vulture
	$(BIN)/python -m pytest -n 2
	$(MAKE) bench-smoke

# every script in benchmarks/ must still run (small sizes, seconds each, nothing written):
# a script that rots fails CI
bench-smoke: setup
	$(BIN)/python benchmarks/planner.py --quick --no-write > /dev/null
	$(BIN)/python benchmarks/successor_rate.py --quick > /dev/null
	$(BIN)/python benchmarks/startup.py --quick > /dev/null
	$(BIN)/python benchmarks/grounded.py --quick > /dev/null
	$(BIN)/python benchmarks/epf_1d.py --quick > /dev/null
	$(BIN)/python benchmarks/scale_out.py --quick > /dev/null
	$(BIN)/python benchmarks/push_support.py --quick > /dev/null
	$(BIN)/python benchmarks/epf_2d_edges.py --quick > /dev/null
	$(BIN)/python benchmarks/epf.py --quick > /dev/null
	$(BIN)/python benchmarks/epf_quality.py --quick > /dev/null
	$(BIN)/python benchmarks/geometry.py --quick > /dev/null
	$(BIN)/python benchmarks/crosscheck.py --quick > /dev/null
	$(BIN)/python benchmarks/robot.py --quick > /dev/null
	$(BIN)/python benchmarks/recording.py --quick > /dev/null
	$(BIN)/python benchmarks/recognition.py --quick > /dev/null
	$(BIN)/python benchmarks/evo_odometry.py --quick > /dev/null
	$(BIN)/python benchmarks/evo_tuning.py --quick --jobs 1 > /dev/null
	$(BIN)/python benchmarks/symbolic.py --quick --no-write > /dev/null
	$(BIN)/python benchmarks/up_model.py --quick --no-write > /dev/null
	$(BIN)/python benchmarks/relational.py --quick --no-write > /dev/null
	$(BIN)/python benchmarks/ipc_blocks.py --quick --no-write > /dev/null
	$(BIN)/python benchmarks/learning.py --quick > /dev/null
	$(BIN)/python benchmarks/reliability.py --quick > /dev/null
	$(BIN)/python benchmarks/report.py --quick > /dev/null
	$(BIN)/python benchmarks/differential_cases.py --quick > /dev/null
	$(BIN)/python benchmarks/studio.py --quick --no-write > /dev/null

bench: setup
	$(BIN)/python benchmarks/planner.py

lint: setup
	$(BIN)/ruff check .
	$(BIN)/python tools/lint_imports.py
	$(BIN)/vulture

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis
