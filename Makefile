# mpldd — the two commands a newcomer runs, and the ones behind them.
CARGO ?= cargo

.PHONY: all build test demo lint bench profile clean

all: build

build:
	$(CARGO) build --release

## Everything that must pass: the Rust tests in release mode (physics at coarse resolution).
test: lint
	$(CARGO) test --release --lib --bins --tests

## The main job (for now the command-line tool; the FMU issue moves it to FMPy):
## run the default scene and write its observables to out/.
demo: build .venv/ready
	mkdir -p out
	./target/release/mpldd run cases/falling_blob.toml --csv out/falling_blob.csv
	.venv/bin/python scripts/plot_observables.py out/falling_blob.csv out/falling_blob.png

## The Python environment of the demo (and, later, the FMPy tests).
.venv/ready: requirements.txt
	python3 -m venv .venv
	.venv/bin/pip install --quiet -r requirements.txt
	touch .venv/ready

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --release --all-targets -- -D warnings

## Criterion benchmarks: neighbour search and one full two-phase step at 1e4 and 1e5 points.
bench:
	$(CARGO) bench

## Where the time of a step goes, at about 1e4 and 1e5 points.
profile: build
	./target/release/mpldd profile benches/bubble_without_surface_tension.toml --set numerics.particle_spacing=0.0142857 --steps 20
	./target/release/mpldd profile benches/bubble_without_surface_tension.toml --set numerics.particle_spacing=0.004464 --steps 5

clean:
	$(CARGO) clean
	rm -rf out
