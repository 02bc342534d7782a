# The two commands of the README, and a few conveniences. Each target installs what it needs first.
#   make all    the main job (see README)
#   make test   build and pass the whole test suite
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
DEM = $(BUILD)/src/app/dem

.PHONY: all test build deps demo bench clean

all: demo

deps:
	scripts/install-deps.sh build

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# A small silo filled batch-wise, then its slab profile (results/demo/).
demo: build
	mkdir -p results/demo
	$(DEM) check scenes/demo-silo.yaml
	$(DEM) run scenes/demo-silo.yaml --out results/demo/silo.h5
	$(DEM) profile results/demo/silo.h5

bench: build
	bench/run-benchmarks.sh $(BUILD)

clean:
	rm -rf $(BUILD)
