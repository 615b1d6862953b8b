# make demo: install what is missing, build, render graphs/default.json.
# make test: install what is missing, build, run the whole test suite, then the same suite
#            again in an AddressSanitizer + UndefinedBehaviorSanitizer build (test-sanitize).
# make fuzz: the libFuzzer targets (clang), each for FUZZ_SECONDS.
# make soak: every graph in graphs/ rendered 300 times in one process: bytes identical, peak
#            RSS flat after warm-up (within 5 %), the value cache within its bound.
# make bench-raycast: README's ray-casting table (grid, BVH, Embree default and fastest, the
#            ratios) from one interleaved run of the Raycast benchmarks.
# make bench-scale: the painter's and BSP scale study (bench/ScaleBench.cpp).
# make bench-mesa: frame time of bench/scenes against Mesa's llvmpipe and softpipe (OSMesa).
# make bench-mesa-textures, bench-mesa-antialiasing: texture filters and anti-aliasing against
#            llvmpipe's, error and time side by side.
# make bench-composite: the sort-last composite over MPI for 1 … COMPOSITE_RANKS ranks, time and
#            bytes per rank against the cost model (README, "Rendering on several machines").
# make bench-mpi-memory: peak memory per rank of `mpirun -np MEMORY_RANKS rasterflow run` against
#            one process on an 8.4M-triangle grid (scripts/bench-mpi-memory.py).
# make bench-paraview: RasterFlow's sort-last frame and composite against ParaView's pvbatch with
#            IceT on the same mesh and ranks, N = PARAVIEW_RANKS (needs paraview; not in deps).
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# The sanitizer build: every target (core, plugins, CLI, tests) with the same flags, so the
# plugins dlopen'ed by the CLI and the tests share the executable's sanitizer runtime.
SAN_BUILD ?= build-san
SAN_CMAKE_FLAGS = -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 -DRASTERFLOW_SANITIZE=ON \
                  -DRASTERFLOW_WITH_VTK=OFF -DRASTERFLOW_BUILD_BENCH=OFF
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1 \
          UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
SOAK_RUNS ?= 200
FUZZ_TARGETS = graph mesh

.PHONY: deps configure build demo test test-normal test-sanitize fuzz soak bench bench-raycast bench-scale bench-mesa bench-mesa-textures bench-mesa-antialiasing bench-composite bench-mpi-memory bench-paraview tradeoffs clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/rasterflow run graphs/default.json -o out/default
	@echo "image: $(CURDIR)/out/default/image.png"

test: test-normal
	@$(MAKE) --no-print-directory test-sanitize

test-normal: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	@cmake -S . -B $(SAN_BUILD) $(SAN_CMAKE_FLAGS) > /dev/null
	@cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS)

# Each target runs FUZZ_SECONDS from the seed corpus in tests/fuzz/corpus/<target>; new inputs
# go to $(FUZZ_BUILD)/corpus/<target>, a crashing input to $(FUZZ_BUILD)/artifacts/ (copy it to
# tests/fuzz/regressions/<target>/ with the fix).
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DRASTERFLOW_FUZZ=ON $(SAN_CMAKE_FLAGS) > /dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/artifacts; \
	  echo "fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  $(SAN_ENV) $(FUZZ_BUILD)/bin/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$t- \
	    $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t || exit 1; \
	done

bench: build
	$(BUILD)/bin/rasterflow_bench

RAYCAST_REPETITIONS ?= 3
bench-raycast: build
	scripts/raycast-table.py $(BUILD)/bin/rasterflow_bench $(RAYCAST_REPETITIONS)

bench-scale: build
	$(BUILD)/bin/rasterflow_bench --benchmark_filter=Scale

# The table RasterFlow is judged by: each scene of bench/scenes through RasterFlow (1 and 2
# threads) and through OSMesa (llvmpipe with LP_NUM_THREADS=1 and 2, softpipe), interleaved;
# results.md/.csv, stages.csv and both pictures per scene go to $(BUILD)/bench-mesa/.
BENCH_MESA_SECONDS ?= 2
soak: build
	$(BUILD)/bin/rasterflow_soak --runs $(SOAK_RUNS)

# The texture filters against llvmpipe's: graphs/tradeoff_texture_filter.json at 960×540, each
# filter's error against 8 × 8 supersampled nearest lookups and its frame time, both sides.
bench-mesa-textures: build
	@test -x $(BUILD)/bin/rasterflow_bench_mesa || { \
	  echo "error: $(BUILD)/bin/rasterflow_bench_mesa was not built (needs libosmesa6-dev)" >&2; exit 2; }
	$(BUILD)/bin/rasterflow_bench_mesa --textures graphs/tradeoff_texture_filter.json --size 960x540 \
	  --out $(BUILD)/bench-mesa-textures --seconds $(BENCH_MESA_SECONDS)

# Supersampling and multisampling against llvmpipe's multisampling on the anti-aliasing scene.
bench-mesa-antialiasing: build
	@test -x $(BUILD)/bin/rasterflow_bench_mesa || { \
	  echo "error: $(BUILD)/bin/rasterflow_bench_mesa was not built (needs libosmesa6-dev)" >&2; exit 2; }
	$(BUILD)/bin/rasterflow_bench_mesa --antialiasing graphs/tradeoff_antialiasing.json --size 960x720 \
	  --out $(BUILD)/bench-mesa-antialiasing --seconds $(BENCH_MESA_SECONDS)

bench-mesa: build
	@test -x $(BUILD)/bin/rasterflow_bench_mesa || { \
	  echo "error: $(BUILD)/bin/rasterflow_bench_mesa was not built (needs libosmesa6-dev)" >&2; exit 2; }
	$(BUILD)/bin/rasterflow_bench_mesa --scenes bench/scenes --out $(BUILD)/bench-mesa \
	  --seconds $(BENCH_MESA_SECONDS)

COMPOSITE_RANKS ?= 4
MEMORY_RANKS ?= 4
COMPOSITE_SIZES ?= 640x480,1280x720,1920x1080
bench-mpi-memory: build
	@scripts/bench-mpi-memory.py --rasterflow $(BUILD)/bin/rasterflow --ranks $(MEMORY_RANKS) \
	  --out $(BUILD)/bench-mpi-memory

bench-composite: build
	@test -x $(BUILD)/bin/rasterflow_bench_composite || { \
	  echo "error: $(BUILD)/bin/rasterflow_bench_composite was not built (needs libopenmpi-dev)" >&2; exit 2; }
	@for n in $$(seq 1 $(COMPOSITE_RANKS)); do \
	  out=$$(mpirun --oversubscribe $$( [ "$$(id -u)" = 0 ] && echo --allow-run-as-root ) -np $$n \
	    $(BUILD)/bin/rasterflow_bench_composite --sizes $(COMPOSITE_SIZES)); status=$$?; \
	  if [ $$n = 1 ]; then echo "$$out"; else echo "$$out" | tail -n +3; fi; \
	  [ $$status = 0 ] || exit 1; \
	done

# ParaView is the benchmark's alone: neither install-deps.sh nor CI installs it. On Debian 12
# python3-paraview conflicts with python3-vtk9, so installing it removes libvtk9-dev: build
# first (this target does not run `build`, whose deps step would put VTK back and ParaView
# out), then install ParaView, run this, and `make deps` to restore VTK. Table, both
# pictures per N and results.json go to $(BUILD)/bench-paraview/.
PARAVIEW_RANKS ?= 1,2,4
PARAVIEW_REPEAT ?= 5
PARAVIEW_RUNS ?= 3
bench-paraview:
	@test -x $(BUILD)/bin/rasterflow || { \
	  echo "error: $(BUILD)/bin/rasterflow is not built: make build first" >&2; exit 2; }
	@command -v pvbatch > /dev/null || { \
	  echo "error: pvbatch not found: apt-get install paraview python3-paraview (it removes" \
	       "libvtk9-dev; make deps restores it)" >&2; exit 2; }
	scripts/bench-paraview.py --rasterflow $(BUILD)/bin/rasterflow --ranks $(PARAVIEW_RANKS) \
	  --repeat $(PARAVIEW_REPEAT) --runs $(PARAVIEW_RUNS) --out $(BUILD)/bench-paraview

# Regenerates README's "What accuracy costs" tables and plots (docs/tradeoffs/), and the size
# sweeps of graphs/tradeoff_sizes.txt.
tradeoffs: build
	BUILD=$(BUILD) scripts/tradeoffs.sh
	BUILD=$(BUILD) scripts/tradeoff-sizes.py

clean:
	rm -rf $(BUILD) out
