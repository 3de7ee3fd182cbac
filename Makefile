# Thin wrapper over CMake. `make demo` and `make test` install missing Debian packages first.
SANITIZE ?= 0
JOBS ?= 2
ifeq ($(SANITIZE),1)
BUILD ?= build-sanitize
CMAKE_FLAGS += -DSLUNG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLUNG_BUILD_BENCHMARKS=OFF
else
BUILD ?= build
CMAKE_FLAGS += -DCMAKE_BUILD_TYPE=Release
endif
DEMO_OUT ?= out/demo

FUZZ_RUNS ?= 100000
FUZZ_SECONDS ?= 0
FUZZ_TARGETS ?= scenario schedule design sweep journal simulate

.PHONY: all deps configure build test demo bench clean format fuzz

all: build

deps:
	@scripts/install-deps

configure: deps
	@mkdir -p $(BUILD)
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD)/configure.log 2>&1 || \
	  (cat $(BUILD)/configure.log; exit 1)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@scripts/demo $(BUILD) $(DEMO_OUT)

bench: build
	@scripts/bench $(BUILD)

# libFuzzer (clang, ASan + UBSan, assertions on) on every reader for FUZZ_RUNS executions each,
# or FUZZ_SECONDS seconds if that comes first (docs/robustness.md).
fuzz:
	@scripts/install-deps --fuzz
	@mkdir -p build-fuzz
	@cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSLUNG_FUZZ=ON -DSLUNG_BUILD_TESTS=OFF \
	  -DSLUNG_BUILD_BENCHMARKS=OFF -DSLUNG_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=None \
	  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" > build-fuzz/configure.log 2>&1 || \
	  (cat build-fuzz/configure.log; exit 1)
	cmake --build build-fuzz -j$(JOBS) $(addprefix --target fuzz_,$(FUZZ_TARGETS))
	@FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/fuzz build-fuzz $(FUZZ_RUNS) $(FUZZ_TARGETS)

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf build build-sanitize build-fuzz
