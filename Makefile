# blastsph: thin wrapper around CMake (README "Quick start").
#   make demo   install missing Debian packages, build, run the headline case, plot into out/
#   make test   the same set-up, then the whole test suite (CTest + GoogleTest)
#   make paper  the paper's cases at paper resolution (long)
#   make bench  benchmarks, recorded in docs/benchmarks.md
#   make fuzz   libFuzzer runs of the case-file and checkpoint readers (clang)
#   make test-clang  the whole suite built with clang 14, and its outputs compared with g++'s
PY      := /usr/bin/python3
BUILD   := build
JOBS    := $(shell nproc)
BIN     := $(BUILD)/blastsph

.PHONY: all deps build demo test test-sanitize test-clang paper bench fuzz clean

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

test-clang: build
	cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14
	cmake --build build-clang -j$(JOBS)
	cd build-clang && OMP_NUM_THREADS=1 ctest --output-on-failure --timeout 1200
	tools/compare_builds.sh $(BIN) build-clang/blastsph

paper: build
	$(BIN) run cases/tnt_1d.toml -o out/tnt_1d
	$(PY) tools/plot.py tnt_1d out/tnt_1d cases/tnt_1d.toml --exe $(BIN)
	$(PY) tools/fig7_reaction_zone.py --exe $(BIN) --out out/fig7
	$(BIN) run cases/tnt_slab_2d.toml -o out/tnt_slab_2d
	$(PY) tools/plot.py slab_2d out/tnt_slab_2d cases/tnt_slab_2d.toml --exe $(BIN)
	mkdir -p out/slab_front
	$(PY) tools/slab_front_study.py --exe $(BIN) --out out/slab_front --only w10_point_L100,w10_plane_L100,w10_plane_L60 --gradient-correction > out/slab_front/table_gc.md && cat out/slab_front/table_gc.md
	$(PY) tools/slab_front_study.py --exe $(BIN) --out out/slab_front --plot out/slab_front/slab_front.png > out/slab_front/table.md && cat out/slab_front/table.md
	$(PY) tools/lagrange_burn.py --geometry cylindrical > out/slab_front/lagrange_cylindrical.txt && cat out/slab_front/lagrange_cylindrical.txt
	$(BIN) run cases/rock_blast_2d.toml -o out/rock_blast_2d
	$(PY) tools/plot.py rock_2d out/rock_blast_2d cases/rock_blast_2d.toml --exe $(BIN)
	$(BIN) fragments cases/rock_blast_2d.toml out/rock_blast_2d
	$(BIN) run cases/rock_blast_2d_cube_root.toml -o out/rock_blast_2d_cube_root
	$(PY) tools/plot.py rock_2d out/rock_blast_2d_cube_root cases/rock_blast_2d_cube_root.toml --exe $(BIN)
	$(BIN) fragments cases/rock_blast_2d_cube_root.toml out/rock_blast_2d_cube_root
	$(BIN) run cases/rock_blast_2d_mirrored.toml -o out/rock_blast_2d_mirrored
	$(BIN) fragments cases/rock_blast_2d_mirrored.toml out/rock_blast_2d_mirrored
	$(PY) tools/interface_rule_study.py --zone out/rock_blast_2d
	$(PY) tools/interface_rule_study.py --zone out/rock_blast_2d_mirrored
	mkdir -p out/interface_rule
	$(PY) tools/interface_rule_study.py --exe $(BIN) --out out/interface_rule --plot out/interface_rule/interface_stress_rule.png > out/interface_rule/table.txt && cat out/interface_rule/table.txt

bench: build
	$(PY) tools/bench.py --exe $(BIN) --case cases/tnt_slab_2d.toml --end-time 2e-6 --repeat 3 --out out/bench_slab.json --record docs/benchmarks.md
	$(PY) tools/bench.py --exe $(BIN) --case cases/tnt_1d.toml --end-time 14.4e-6 --out out/bench_tnt_1d.json

fuzz: deps
	sh tools/fuzz.sh 60

clean:
	rm -rf $(BUILD) build-sanitize out
