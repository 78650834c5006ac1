# Thin wrapper around CMake (as DuckDB does). The two README commands:
#   make run [PORT=N]   install what is missing, build Release, run the service
#   make test           install what is missing, build, run every test with ctest
BUILD_TYPE ?= Release
BUILD_DIR  ?= build/$(shell echo $(BUILD_TYPE) | tr A-Z a-z)
PORT       ?= 8080
HOST       ?= 127.0.0.1
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build run test bench demo clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Until the HTTP service lands, `make run` runs the bundled demo job.
run: build
	$(BUILD_DIR)/mcbench run scenarios/jobs/demo.json --threads $(JOBS)

demo: run

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/mcb_bench

clean:
	rm -rf build
