# The two set-up commands of the README. Each installs the Debian packages it is missing.
#   make demo   build (Release) and tune the paper's 1->3 upshift: design, weights, check
#   make test   build with warnings as errors and run the whole suite through ctest, then the
#               same suite again under address and undefined-behaviour sanitizers, then replay
#               the fuzz corpus through the libFuzzer harness (clang)
#   make test-sanitize   only the sanitizer run
#   make test-fuzz       only the fuzz corpus replay
#   make fuzz   fuzz the config loader and the tune pipeline for FUZZ_SECONDS (default 600);
#               new inputs go to build/fuzz/corpus, findings to build/fuzz/findings
#   make fuzz-readers  the same for the ELF and A2L readers of mpctune a2l, FUZZ_SECONDS each
#   make bench  tuning latency, beside GNU Octave and scipy (docs/performance.md)
#   make golden rewrite the golden gain headers in tests/golden/ from the examples
#   make package build the Debian package build/default/mpctune_VERSION_ARCH.deb (CPack)

# What the build needs (make demo), and what only the suite needs besides (make test): the fuzz
# harness's compiler, the MISRA checker, the formatter and linter, the browser that renders the
# HTML report, the Python example's plotting.
PACKAGES := cmake ninja-build g++ pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev \
            libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libfmt-dev coinor-libipopt-dev \
            libnlopt-dev libplplot-dev plplot-driver-cairo \
            libblas3 liblapack3 libopenblas0-pthread python3 help2man \
            pybind11-dev python3-pybind11 python3-dev python3-numpy
TEST_PACKAGES := clang libclang-rt-14-dev cppcheck clang-format clang-tidy python3-matplotlib python3-pil chromium
BENCH_PACKAGES := octave octave-control python3-scipy hyperfine
# ctest runs this many tests at once (the ones that must run alone say so: RUN_SERIAL).
JOBS ?= $(shell nproc)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
DEMO_OUT := build/default/demo

FUZZ_SECONDS ?= 600
FUZZ_DIRS := ../../fuzz/regressions ../../examples ../../tests/bad_configs

.PHONY: all deps test-deps bench-deps install-missing demo test test-sanitize test-fuzz fuzz fuzz-readers bench golden package clean
all: demo

deps:
	@$(MAKE) --no-print-directory install-missing WANTED="$(PACKAGES)"

test-deps:
	@$(MAKE) --no-print-directory install-missing WANTED="$(PACKAGES) $(TEST_PACKAGES)"

bench-deps:
	@$(MAKE) --no-print-directory install-missing WANTED="$(PACKAGES) $(BENCH_PACKAGES)"

install-missing:
	@missing=$$(for p in $(WANTED); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	done); \
	if [ -n "$$missing" ]; then \
	  echo "make: installing missing Debian packages:" $$missing; \
	  $(SUDO) apt-get update && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	fi

demo: deps
	cmake --preset default
	cmake --build --preset default --target mpctune_cli
	mkdir -p $(DEMO_OUT)
	./build/default/cli/mpctune tune examples/hdct_1to3_upshift.yaml \
	  --json $(DEMO_OUT)/hdct_1to3_upshift.json --csv $(DEMO_OUT)/hdct_1to3_upshift.csv \
	  --plot $(DEMO_OUT)/hdct_1to3_upshift.png --report $(DEMO_OUT)/hdct_1to3_upshift.html \
	  --header $(DEMO_OUT)/hdct_sync_gains.h
	@echo "wrote $(DEMO_OUT)/hdct_sync_gains.h and hdct_1to3_upshift.json, .csv, .png, .html"
	@echo
	@echo "The default rule's design of the same shift (the gentlest over every Np up to 60):"
	./build/default/cli/mpctune tune examples/hdct_1to3_upshift.yaml --set spec.settling_rule=closed_loop \
	  --set mpc.prediction_horizon=auto --header $(DEMO_OUT)/hdct_sync_gentlest_gains.h \
	  | grep -E '^(chosen|actuator|horizon|mpc|simulation|verdict) '
	@echo "wrote $(DEMO_OUT)/hdct_sync_gentlest_gains.h"

test: test-deps
	cmake --preset ci
	cmake --build --preset ci
	ctest --preset ci -j $(JOBS)
	$(MAKE) --no-print-directory test-sanitize
	$(MAKE) --no-print-directory test-fuzz

test-sanitize: test-deps
	cmake --preset sanitize
	cmake --build --preset sanitize
	ctest --preset sanitize -j $(JOBS)

test-fuzz: test-deps
	cmake --preset fuzz
	cmake --build --preset fuzz
	ctest --preset fuzz -j $(JOBS)

# An input that runs longer than -timeout seconds counts as a finding (Ipopt under the
# sanitizers takes up to about 35 s on the slowest known input; docs/fuzzing.md).
fuzz: test-deps
	cmake --preset fuzz
	cmake --build --preset fuzz
	mkdir -p build/fuzz/corpus build/fuzz/findings
	cd build/fuzz && ./fuzz/mpctune_fuzz_config -max_total_time=$(FUZZ_SECONDS) -timeout=120 \
	  -rss_limit_mb=4096 -dict=../../fuzz/config.dict -artifact_prefix=findings/ \
	  -print_final_stats=1 corpus $(FUZZ_DIRS)

# The readers of mpctune a2l, FUZZ_SECONDS each, one after the other (docs/fuzzing.md).
fuzz-readers: test-deps
	cmake --preset fuzz
	cmake --build --preset fuzz
	mkdir -p build/fuzz/corpus_elf build/fuzz/corpus_a2l build/fuzz/findings_elf build/fuzz/findings_a2l
	cd build/fuzz && ./fuzz/mpctune_fuzz_elf -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	  -artifact_prefix=findings_elf/ -print_final_stats=1 corpus_elf ../../fuzz/elf
	cd build/fuzz && MPCTUNE_FUZZ_ELF=../../fuzz/elf/ecu.elf ./fuzz/mpctune_fuzz_a2l -max_total_time=$(FUZZ_SECONDS) \
	  -timeout=10 -rss_limit_mb=2048 -artifact_prefix=findings_a2l/ -print_final_stats=1 corpus_a2l ../../fuzz/a2l

bench: bench-deps
	cmake --preset default
	cmake --build --preset default --target mpctune_bench mpctune_cli
	./build/default/bench/mpctune_bench
	bench/baselines.sh build/default/cli/mpctune
	bench/runtime_callgrind.sh

# Rewrites tests/golden/*.h from the examples, after a deliberate change to the header, and
# tests/golden/calibration/ (header.storage: calibration: a header and its .c) from two of them.
golden: deps
	cmake --preset ci
	cmake --build --preset ci --target mpctune_cli
	for f in examples/*.yaml; do \
	  ./build/ci/cli/mpctune tune $$f --header tests/golden/$$(basename $$f .yaml).h > /dev/null || exit 1; \
	done
	for f in hdct_1to3_upshift paper_fig5; do \
	  ./build/ci/cli/mpctune tune examples/$$f.yaml --set header.storage=calibration \
	    --header tests/golden/calibration/$$f.h > /dev/null || exit 1; \
	done

package: deps
	cmake --preset default
	cmake --build --preset default
	cd build/default && cpack -G DEB
	@echo "wrote $$(ls build/default/mpctune_*.deb)"

clean:
	rm -rf build
