# make demo: install what is missing, build, render graphs/default.json.
# make test: install what is missing, build, run the whole test suite.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build demo test bench tradeoffs clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/rasterflow run graphs/default.json -o out/default
	@echo "image: $(CURDIR)/out/default/image.png"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/bin/rasterflow_bench

# Regenerates README's "What accuracy costs" tables and plots (docs/tradeoffs/).
tradeoffs: build
	BUILD=$(BUILD) scripts/tradeoffs.sh

clean:
	rm -rf $(BUILD) out
