# tethys: the two commands of the README, and the longer jobs.
#   make run       install what is missing, build the program and the Python package (Release,
#                  build/; not the tests), run the default scenario, write
#                  out/stss-3body-stationkeeping/ with the time series, summary and figures
#   make test      build and run every test (ctest: the viewer's in headless chromium among them),
#                  the format check and the linters, and the C++ tests that do not need the
#                  program again with -fsanitize=address,undefined (clang, build-asan/; not the
#                  longest runs, label long)
#   make validate  the long validation runs and docs/validation.md (not part of make test)
#   make bench     Google Benchmark, Release (not part of make test): the cost table and log-log plot
#                  (docs/performance/cost_vs_links.*), then every scenario end to end
#                  (docs/performance/scenarios.md), the stiff 21-link chain explicit against
#                  implicit (docs/performance/stiff.md), the environment's paired ratios, and the
#                  Python package's overhead and sweep throughput (bench/python_bench.py); about
#                  20 min
#   make fuzz      the libFuzzer target over the scenario reader, --set, compile, the initial
#                  state, one state derivative and a few integrator steps (clang, ASan/UBSan,
#                  build-fuzz/) for FUZZ_SECONDS, in fork mode on JOBS processes (a finding is
#                  kept and the campaign goes on); findings go to fuzz/crashes/, which make test
#                  replays; the corpus grows in build-fuzz/corpus, kept between campaigns
JOBS ?= 2
BENCH_REPS ?= 30
SCENARIO ?= scenarios/stss-3body-stationkeeping.yaml
OUT ?= out/stss-3body-stationkeeping
CMAKE_FLAGS ?=
FUZZ_SECONDS ?= 300

.PHONY: run test deps deps-test configure build build-all build-asan validate bench fuzz clean format

deps:
	@bash scripts/install_deps.sh

configure: deps
	cmake --preset release $(CMAKE_FLAGS)

# The program and the Python package (what make run needs); build-all adds the tests.
build: configure
	cmake --build build -j$(JOBS) --target programs

build-all: configure
	cmake --build build -j$(JOBS)

run: build
	./build/tethys run $(SCENARIO) -o $(OUT)
	./build/tethys plot $(OUT)
	./build/tethys view $(OUT)
	@echo "tethys: results in $(OUT)/ (timeseries.csv, geometry.bin, summary.json, state.json to continue the run from, the figures *.png, view.html: open it in a browser)"

# The library and its C++ tests under the sanitizers (the program and its tests run in the
# Release pass); the configurations are CMakePresets.json's, the sanitizer pass's test selection
# its asan test preset (not the labels long, install, lint).
# clang: under the sanitizers it compiles the library and the tests in about 0.6 of g++ 12's
# time (docs/performance.md 6); the Release pass stays with g++.
# -g1: line tables only, which is what the sanitizers' reports need (file:line in every frame);
# full debug information made the heaviest unit compile 1.6x longer and its object 5.5x larger.
build-asan: deps-test
	cmake --preset asan $(CMAKE_FLAGS)
	cmake --build build-asan -j$(JOBS)

deps-test:
	@bash scripts/install_deps.sh test

test: deps-test build-all build-asan
	ctest --preset release -j$(JOBS)
	ctest --preset asan -j$(JOBS)

validate: build-all
	bash scripts/validate.sh

bench: deps
	cmake --preset bench
	cmake --build build-bench -j$(JOBS)
	./build-bench/bench/tethys_bench --benchmark_repetitions=$(BENCH_REPS) --benchmark_min_time=0.05 \
	  --benchmark_enable_random_interleaving=true \
	  --benchmark_report_aggregates_only=true --benchmark_out=build-bench/bench.json --benchmark_out_format=json
	/usr/bin/python3 scripts/bench_report.py build-bench/bench.json
	/usr/bin/python3 scripts/bench_scenarios.py build-bench/tethys 5
	/usr/bin/python3 scripts/bench_stiff.py build-bench/tethys 5
	/usr/bin/python3 scripts/bench_beads.py build-bench/tethys 5
	/usr/bin/python3 scripts/paired_ratio.py build-bench/bench/tethys_profile
	PYTHONPATH=build-bench/python /usr/bin/python3 bench/python_bench.py

fuzz:
	@bash scripts/install_deps.sh fuzz
	cmake --preset fuzz
	cmake --build build-fuzz -j$(JOBS) --target scenario_fuzzer
	mkdir -p build-fuzz/corpus fuzz/crashes
	./build-fuzz/fuzz/scenario_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=20 \
	  -rss_limit_mb=4096 -fork=$(JOBS) -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
	  -artifact_prefix=fuzz/crashes/ build-fuzz/corpus fuzz/corpus scenarios

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-asan build-bench build-fuzz
