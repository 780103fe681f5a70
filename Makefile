# Thin wrapper: every target installs what is missing, configures and builds on its own.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DOBSVERIFY_WERROR=ON
endif

.PHONY: all deps configure build test install reproduce bench asan format clean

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

reproduce: build
	@$(BUILD)/obsverify reproduce --out reports/out

bench: build
	@$(BUILD)/obsverify-bench --benchmark_counters_tabular=true

# AddressSanitizer + UBSan build of the tests, in its own folder.
asan: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSVERIFY_SANITIZE=ON \
	  -DOBSVERIFY_BUILD_BENCH=OFF -DOBSVERIFY_PYTHON=OFF >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ctest --output-on-failure -j $(JOBS)

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf $(BUILD) build-asan
