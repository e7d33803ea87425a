# mpldd — the two commands a newcomer runs, and the ones behind them.
CARGO ?= cargo

.PHONY: all build test demo lint bench clean

all: build

build:
	$(CARGO) build --release

## Everything that must pass: the Rust tests in release mode (physics at coarse resolution).
test:
	$(CARGO) build --release --all-targets
	$(CARGO) test --release

## The main job (for now the command-line tool; the FMU issue moves it to FMPy):
## run the default scene and write its observables to out/.
demo: build
	mkdir -p out
	./target/release/mpldd run cases/falling_blob.toml --csv out/falling_blob.csv
	@echo "wrote out/falling_blob.csv"

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --release --all-targets -- -D warnings

bench:
	$(CARGO) bench

clean:
	$(CARGO) clean
	rm -rf out
