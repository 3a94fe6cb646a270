# blastsph: thin wrapper around CMake (README "Quick start").
#   make demo   install missing Debian packages, build, run the headline case, plot into out/
#   make test   the same set-up, then the whole test suite (CTest + GoogleTest)
#   make paper  the paper's cases at paper resolution (long)
#   make bench  benchmarks, recorded in docs/benchmarks.md
PY      := /usr/bin/python3
BUILD   := build
JOBS    := $(shell nproc)
BIN     := $(BUILD)/blastsph

.PHONY: all deps build demo test test-sanitize paper bench clean

all: build

deps:
	@sh tools/install_deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	$(BIN) run cases/tnt_1d.toml -o out/tnt_1d
	$(BIN) run cases/sod.toml -o out/sod -q
	$(PY) tools/plot.py tnt_1d out/tnt_1d cases/tnt_1d.toml --exe $(BIN)
	$(PY) tools/plot.py sod out/sod cases/sod.toml --exe $(BIN)
	@echo "results and plots are in out/"

test: build
	cd $(BUILD) && OMP_NUM_THREADS=1 ctest --output-on-failure --timeout 1200

test-sanitize: deps
	cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DBLASTSPH_SANITIZE=ON -DBLASTSPH_BENCH=OFF
	cmake --build build-sanitize -j$(JOBS)
	cd build-sanitize && ctest --output-on-failure -L unit

paper: build
	$(BIN) run cases/tnt_1d.toml -o out/tnt_1d
	$(PY) tools/plot.py tnt_1d out/tnt_1d cases/tnt_1d.toml --exe $(BIN)
	$(PY) tools/fig7_reaction_zone.py --exe $(BIN) --out out/fig7

bench: build
	$(PY) tools/bench.py --exe $(BIN)

clean:
	rm -rf $(BUILD) build-sanitize out
