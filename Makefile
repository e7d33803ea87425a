# mpldd — the two commands a newcomer runs, and the ones behind them.
CARGO ?= cargo

SCENES := $(wildcard cases/*.toml)

# Every build leaves the build machine's paths out of its binaries: the
# checkout reads as mpldd/, the cargo home (its registry sources) as cargo/.
CARGO_HOME_DIR := $(or $(CARGO_HOME),$(HOME)/.cargo)
REMAP := --remap-path-prefix=$(CURDIR)=mpldd --remap-path-prefix=$(CARGO_HOME_DIR)=cargo
RUSTFLAGS := $(strip $(filter-out $(REMAP),$(RUSTFLAGS)) $(REMAP))
export RUSTFLAGS
PYTHON := .venv/bin/python

.PHONY: all build fmu test test-rust test-python demo validate perf lint bench profile clean

all: build

build:
	$(CARGO) build --release

## Every scene in cases/ as target/fmu/<scene>.fmu (one shared binary, the scene in resources/).
fmu: build
	@mkdir -p target/fmu
	@for scene in $(SCENES); do \
		./target/release/mpldd pack $$scene -o target/fmu/$$(basename $$scene .toml).fmu || exit 1; \
	done

## Everything that must pass: lint, the Rust tests in release mode (physics at
## coarse resolution), then the FMUs through FMPy (pytest).
test: lint test-rust test-python

test-rust:
	$(CARGO) test --release --lib --bins --tests

test-python: fmu .venv/ready
	$(PYTHON) -m pytest -q tests/python

## The main job: build the FMUs and run the default scene (the rising bubble)
## under fmpy.simulate_fmu, writing a CSV of its outputs and a PNG plot to out/.
demo: fmu .venv/ready
	$(PYTHON) scripts/demo.py target/fmu/rising_bubble.fmu out

## Full-resolution validation of the surface-tension cases through their FMUs:
## writes docs/validation.md and docs/validation/*.png (about 70 minutes on 2 cores).
validate: fmu .venv/ready
	$(PYTHON) scripts/validate.py

## What a step costs at 1e4 to 1e6 points on one and two threads, the
## pressure solve against memory bandwidth, and Hysing case 1's errors against
## wall time beside the build before the faster pressure solve (built here):
## writes docs/performance.md and docs/performance/*.png (about 15 minutes).
perf: fmu .venv/ready
	$(PYTHON) scripts/perf.py $(PERF_ARGS)

## The Python environment of the demo and the FMPy tests.
.venv/ready: requirements.txt
	python3 -m venv .venv
	.venv/bin/pip install --quiet -r requirements.txt
	touch .venv/ready

lint:
	python3 scripts/module_graph.py
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --release --all-targets -- -D warnings

## Criterion benchmarks: neighbour search, one full two-phase step at 1e4 and
## 1e5 points, and the pressure solve (setup, reusing a hierarchy, with its own).
bench:
	$(CARGO) bench

## Where the time of a step goes, at about 1e4 and 1e5 points.
profile: build
	./target/release/mpldd profile benches/bubble_without_surface_tension.toml --set numerics.particle_spacing=0.0142857 --steps 20
	./target/release/mpldd profile benches/bubble_without_surface_tension.toml --set numerics.particle_spacing=0.004464 --steps 5

clean:
	$(CARGO) clean
	rm -rf out
