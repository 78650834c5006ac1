# Thin wrapper around CMake (as DuckDB does). The two README commands:
#   make run [PORT=N]   install what is missing, build Release, run the service
#   make test           install what is missing, build, run every test with ctest
BUILD_TYPE ?= Release
BUILD_DIR  ?= build/$(shell echo $(BUILD_TYPE) | tr A-Z a-z)
PORT       ?= 8080
HOST       ?= 127.0.0.1
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=
# Ninja when it is installed (scripts/install-deps.sh installs it): it keeps both cores busy
# through a cold build's few large unity files better than make. A build directory keeps the
# generator it was configured with.
GENERATOR  ?= $(if $(shell command -v ninja 2>/dev/null),Ninja,Unix Makefiles)

.PHONY: all deps build run test bench demo clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The HTTP service on $(HOST):$(PORT), jobs stored in var/mcbench.db (`make run PORT=9000`).
run: build
	@mkdir -p var
	@echo "dashboard:     http://$(HOST):$(PORT)/   (open this: submit the demo sweep, see its plots)"
	@echo "health:        http://$(HOST):$(PORT)/v1/health"
	@echo "submit a job:  curl -s -X POST http://$(HOST):$(PORT)/v1/jobs -H 'Content-Type: application/json' --data @scenarios/jobs/demo.json"
	@echo "then poll:     curl -s http://$(HOST):$(PORT)/v1/jobs/<id>   and   .../v1/jobs/<id>/result"
	$(BUILD_DIR)/mcbench serve --host $(HOST) --port $(PORT) --db var/mcbench.db

# The bundled demo job, locally, without the service.
demo: build
	$(BUILD_DIR)/mcbench run scenarios/jobs/demo.json --threads $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# Micro-benchmarks, always a Release build in build/release (short runs, about 2 minutes; more
# precise: `make bench BENCH_MIN_TIME=1`), then bench/side_by_side.sh: the PF against the numpy
# peer at N = 100, 1000, 10^4 and thread scaling of a sweep and of one N = 10^6 trial (a few
# minutes more; `make bench BIG_N=100000` for a shorter big trial).
BENCH_MIN_TIME ?= 0.05
BIG_N ?= 1000000
bench:
	$(MAKE) build BUILD_TYPE=Release BUILD_DIR=build/release
	build/release/bench/mcb_bench --benchmark_min_time=$(BENCH_MIN_TIME) $(BENCH_ARGS)
	BIG_N=$(BIG_N) bench/side_by_side.sh build/release

clean:
	rm -rf build
