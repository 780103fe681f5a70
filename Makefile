# Thin wrapper: every target installs what is missing, configures and builds on its own.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DOBSVERIFY_WERROR=ON
endif

.PHONY: all deps configure build test install reproduce bench asan fuzz format clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The libraries, public headers, CMake package and Python module (docs/extending.md):
# `make install PREFIX=/opt/obsverify`; the default is CMake's (/usr/local).
install: build
	@cmake --install $(BUILD) $(if $(PREFIX),--prefix $(PREFIX))

# The main job builds only the command line and what it links: not the tests, benchmarks or
# Python module (`make test` builds those).
reproduce: configure
	@cmake --build $(BUILD) -j $(JOBS) --target obsverify
	@$(BUILD)/obsverify reproduce --out reports/out

bench: build
	@$(BUILD)/obsverify-bench --benchmark_counters_tabular=true

# AddressSanitizer + UBSan build of the tests, in its own folder: -O1 with line tables (the
# sanitizers' usual level; a shorter build than -O2 -g that still names file:line).
asan: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DOBSVERIFY_SANITIZE=ON \
	  -DOBSVERIFY_BUILD_BENCH=OFF -DOBSVERIFY_PYTHON=OFF -DOBSVERIFY_MPI=OFF >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ctest --output-on-failure -j $(JOBS)

# libFuzzer harnesses (fuzz/), built by clang in their own folder with ASan and UBSan; each runs
# FUZZ_SECONDS and any finding fails: `make fuzz FUZZ_SECONDS=600`. (Warnings are errors in the
# gcc builds; clang's differ, so they are not here.)
FUZZ_SECONDS ?= 60
FUZZERS := rig_log study_file claims model_file
fuzz: deps
	@cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DOBSVERIFY_FUZZ=ON -DOBSVERIFY_BUILD_TESTS=OFF -DOBSVERIFY_BUILD_BENCH=OFF \
	  -DOBSVERIFY_PYTHON=OFF -DOBSVERIFY_WERROR=OFF >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target $(addsuffix _fuzzer,$(FUZZERS))
	@bash fuzz/run.sh build-fuzz $(FUZZ_SECONDS) $(FUZZERS)

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD) build-asan build-fuzz
