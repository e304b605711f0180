# wflab: `make bench` and `make test` work on a fresh Debian 12 machine (they install what is missing).
JOBS      ?= 2
BUILD     ?= build
ASAN      ?= build-asan
CMAKE_ARGS ?=
WERROR    ?= $(if $(CI),ON,OFF)

.PHONY: all deps build test test-asan bench clean

all: build

deps:
	@bash scripts/install_deps.sh

$(BUILD)/CMakeCache.txt: | deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DWFLAB_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

build: deps $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (long tests excluded).
test-asan: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWFLAB_SANITIZE=ON -DWFLAB_BUILD_BENCH=OFF \
	  -DWFLAB_WERROR=$(WERROR) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)
	@cd $(ASAN) && ctest --output-on-failure -j $(JOBS) -LE long

# BENCH_ARGS: extra `wflab bench` options, e.g. BENCH_ARGS="--only greedy,sfo,esc".
bench: build
	@BENCH_ARGS="$(BENCH_ARGS)" bash bench/run_bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN)
