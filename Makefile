# wflab: `make bench` and `make test` work on a fresh Debian 12 machine (they install what is missing).
JOBS      ?= 2
BUILD     ?= build
ASAN      ?= build-asan
CMAKE_ARGS ?=
WERROR    ?= $(if $(CI),ON,OFF)

.PHONY: all deps build test test-asan test-tsan bench bench-micro bench-python bench-matlab bench-scaling bench-ampc-study bench-ampc-design bench-estimation bench-robustness bench-speed docs clean

all: build

deps:
	@bash scripts/install_deps.sh

$(BUILD)/CMakeCache.txt: | deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DWFLAB_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

build: deps $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (long tests excluded), without the
# Python package (its tests need an unsanitized interpreter) and without MPI (OpenMPI's own
# allocations trip LeakSanitizer; the MPI path is tested in the normal build).
test-asan: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWFLAB_SANITIZE=ON -DWFLAB_BUILD_BENCH=OFF -DWFLAB_BUILD_PYTHON=OFF -DWFLAB_WITH_MPI=OFF \
	  -DWFLAB_WERROR=$(WERROR) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)
	@cd $(ASAN) && ctest --output-on-failure -j $(JOBS) -LE long

# The multi-threaded code under ThreadSanitizer: the EnKF members on threads, the AMPC line search (trials on two threads), the
# adjoint's helper thread (model/horizon.cpp) and the optimiser's parallel starts (optim/),
# through their quick tests; no Python, MPI or
# benchmarks (as test-asan). WFLAB_ASSERT stays on.
TSAN ?= build-tsan
# Only the library and these test binaries are built (the other tests are single-threaded).
TSAN_TARGETS ?= unit_estimation_test_enkf unit_control_test_ampc_rti unit_model_test_horizon_warm_start physics_test_horizon_gradient unit_core_test_assert unit_optim_test_steady_optimizer
TSAN_TESTS ?= Enkf\.IsBitIdentical|AmpcRti|HorizonAdjoint|HorizonWarmStart|HorizonGradient|Assert|SteadyOptimizerThreads
# -O2 with line tables only (-g1): TSan's reports keep file:line and function names; the full -g of
# RelWithDebInfo made this build about a third slower (mostly DWARF for Eigen's templates).
TSAN_FLAGS ?= -O2 -g1 -DNDEBUG
test-tsan: deps
	@cmake -S . -B $(TSAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(TSAN_FLAGS)" -DWFLAB_SANITIZE=thread -DWFLAB_BUILD_BENCH=OFF -DWFLAB_BUILD_PYTHON=OFF -DWFLAB_WITH_MPI=OFF \
	  -DWFLAB_WERROR=$(WERROR) >/dev/null
	@cmake --build $(TSAN) -j $(JOBS) --target $(TSAN_TARGETS)
	@cd $(TSAN) && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --output-on-failure -j $(JOBS) -L quick -R '$(TSAN_TESTS)'

# BENCH_ARGS: extra `wflab bench` options, e.g. BENCH_ARGS="--only greedy,sfo,esc".
bench: build
	@BENCH_ARGS="$(BENCH_ARGS)" bash bench/run_bench.sh $(BUILD)

# The AMPC study of issue 10 (controllers.md §2.3a): the author's rule, each factor flipped, the
# separate-α candidates and SFO, 1000 s each from the greedy spin-up, into bench/out/ampc_study/
# (results.md: "AMPC study" table), then bench/out/ampc_study/figures/fig7_ampc_study.png (`make docs`
# copies it to docs/figures/). Not in `make bench`;
# about 30-40 minutes. Exit code 3 of wflab bench (a run diverged) is a result, not a failure.
bench-ampc-study: build
	@rc=0; $(BUILD)/bin/wflab bench --case cases/paper_3x3.yaml --out bench/out/ampc_study --only ampc_study || rc=$$?; \
	  if [ $$rc -ne 0 ] && [ $$rc -ne 3 ]; then exit $$rc; fi
	@/usr/bin/python3 python/wflab/plots.py --ampc-study bench/out/ampc_study --out bench/out/ampc_study/figures

# The AMPC design study of issue 24 (terminal cost, initial guess, horizons, iterations): every
# configuration and SFO from the greedy spin-up, 3000 s each (SFO 10 000 s), into
# bench/out/ampc_design/ (results.md: "AMPC design study" table, the ampc_rti_best pick), then
# bench/out/ampc_design/figures/fig8_ampc_design.png. Not in `make bench`; about 1 hour on 2 busy cores.
bench-ampc-design: build
	@rc=0; $(BUILD)/bin/wflab bench --case cases/paper_3x3.yaml --out bench/out/ampc_design --only ampc_design || rc=$$?; \
	  if [ $$rc -ne 0 ] && [ $$rc -ne 3 ]; then exit $$rc; fi
	@/usr/bin/python3 python/wflab/ampc_design_plot.py bench/out/ampc_design --out bench/out/ampc_design/figures

# Every micro-benchmark (plant incl. the 400 x 200 grid, linearization, SFO, ESC, AMPC-RTI, EnKF),
# median of 5, into bench/out/micro/ (plant_summary.md after a `make bench`); about 15 minutes.
bench-micro: build
	@mkdir -p bench/out/micro
	@for b in plant linearization sfo esc ampc estimation; do \
	  echo "== $${b}_benchmark =="; \
	  $(BUILD)/bin/$${b}_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	    --benchmark_out=bench/out/micro/$${b}.json --benchmark_out_format=json | tee bench/out/micro/$${b}.txt; \
	done
	@if [ -f bench/out/paper/spinup/summary.json ]; then \
	  /usr/bin/python3 bench/summarize_plant.py bench/out/micro/plant.json bench/out/paper/spinup/summary.json \
	    | tee bench/out/micro/plant_summary.md; fi

# Python overhead of the package (Simulator.step, FarmEnv.step, a Python controller's round trip)
# on the paper case at the greedy state, into bench/out/python/; about a minute.
bench-python: build
	@PYTHONPATH=$(BUILD)/python /usr/bin/python3 bench/python/python_overhead.py --out bench/out/python

# Octave's overhead of a plant step over the C++ step (the MEX interface, docs/matlab.md) on the paper
# case at the greedy state (6000 s spin-up), into bench/out/matlab/; seconds. Needs Octave.
bench-matlab: build
	@octave-cli --no-gui --norc --quiet --eval "addpath('$(BUILD)/matlab'); addpath('bench/matlab'); mex_step_overhead()"

# Plant step and SFO update time against grid size (paper farm, 50x25 .. 400x200) and turbine count
# (3x3 .. 10x10 farms), fitted exponents and a log-log figure, into bench/out/scaling/.
bench-scaling: build
	@PYTHONPATH=$(BUILD)/python /usr/bin/python3 bench/scaling/scaling.py --out bench/out/scaling

# Speed of this build against another wflab binary (issues 17, 28), every regime: the plant at the
# greedy steady state, after a yaw step, from uniform flow and replaying AMPC-RTI's transient, SFO
# and AMPC-RTI updates; median step and whole-run time of interleaved runs and their ratios, into
# bench/out/speed/speed.md. BASELINE=path/to/bin/wflab (e.g. a build of main in another worktree).
# ONLY=plant_steady,... for some of them. About 3 minutes with REPS=5 (plus a few the first time).
bench-speed: build
	@if [ -z "$(BASELINE)" ]; then echo "make bench-speed BASELINE=path/to/bin/wflab [REPS=5]"; exit 2; fi
	@/usr/bin/python3 bench/speed/compare.py --baseline "$(BASELINE)" --candidate $(BUILD)/bin/wflab --reps $(or $(REPS),5) --out bench/out/speed $(if $(ONLY),--only $(ONLY))

# docs/cases.md and docs/controllers.md from the code (a test fails when they are stale), and the
# committed figures of README.md and docs/ (docs/figures/) from the last benchmarks' bench/out/.
docs: build
	@/usr/bin/python3 scripts/make_reference_docs.py $(BUILD)/bin/wflab
	@bash scripts/copy_doc_figures.sh .

# SFO, ESC and AMPC-RTI on the paper case under c_f mismatch (+-10 %), 1 % power noise and a 0.3 deg/s
# yaw rate limit, each alone (docs/sweeps.md): a sweep on JOBS workers (resumable: rerun to continue),
# then a table and a figure in bench/out/<sweep name>/. Hours on two cores with the paper's run
# lengths; ROBUSTNESS=cases/sweeps/robustness_paper_short.yaml for a first look.
ROBUSTNESS ?= cases/sweeps/robustness_paper.yaml
bench-robustness: build
	@out=bench/out/$$(basename $(ROBUSTNESS) .yaml); \
	  $(BUILD)/bin/wflab sweep $(ROBUSTNESS) --out $$out --jobs $(JOBS) || [ $$? -eq 3 ]; \
	  /usr/bin/python3 bench/robustness/robustness_table.py $$out

# The estimation study of issue 23 (docs/estimation.md, "The study"): SFO and AMPC-RTI on the
# plant's state against the EnKF (power; power + nacelle anemometers), and ESC, in four situations
# (cases/sweeps/estimation_study.yaml, 28 runs), into bench/out/estimation_study/ (study.md,
# figures/estimation_study.png). Not in `make bench`. A diverged run (exit 3) is a result.
bench-estimation: build
	@$(BUILD)/bin/wflab sweep cases/sweeps/estimation_study.yaml --out bench/out/estimation_study --jobs $(JOBS) --no-figures || [ $$? -eq 3 ]
	@/usr/bin/python3 bench/estimation/estimation_study.py bench/out/estimation_study

clean:
	rm -rf $(BUILD) $(ASAN) $(TSAN)
