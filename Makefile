# Quick start:  make demo   (installs dependencies, builds, runs the pipeline on the
#                            bundled example, writes outputs to out/demo)
#               make test   (builds and runs every test)
# Also:         make python (the Python package in build/python: PYTHONPATH=build/python)
#               make install PREFIX=/usr/local  (tool, libraries, headers, CMake package)
#               make web-deps  (npm packages of web/ and chromium, for the web tests)
#               make photo-deps (npm packages of photo/: the 2D detector photo/detect.mjs)
#               make fuzz      (libFuzzer targets, FUZZ_SECONDS each; docs/reliability.md)
#               make sanitize  (the suite under ASan + UBSan, the threaded parts under TSan)
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
PREFIX ?= /usr/local
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
CLANGXX ?= clang++

.PHONY: all deps web-deps photo-deps configure build test bench demo python install fuzz fuzz-build sanitize clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || \
	  { cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The Python package (docs/python.md); a plain build makes it too when pybind11 and the
# Python headers are there, this target insists on them.
python: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DHOLISTIC_BUILD_PYTHON=ON $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || \
	  { cat $(BUILD).configure.log; exit 1; }
	@cmake --build $(BUILD) -j$(JOBS) --target holistic_python
	@echo "python: import with PYTHONPATH=$(abspath $(BUILD))/python python3 -c 'import holistic'"

install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

bench: build
	@scripts/run-bench $(BUILD)

demo: build
	@scripts/demo $(BUILD)

web-deps:
	@scripts/install-web-deps all

photo-deps:
	@scripts/install-photo-deps

# Every reader's libFuzzer target, one after the other, single process, FUZZ_SECONDS each
# (statistics appended to $(FUZZ_BUILD)/fuzz-stats.tsv).
fuzz-build:
	@command -v $(CLANGXX) >/dev/null || { echo "make fuzz needs clang (apt-get install clang)"; exit 1; }
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=$(CLANGXX) -DHOLISTIC_FUZZ=ON \
	  -DHOLISTIC_BUILD_TESTS=OFF -DHOLISTIC_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug \
	  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g" $(CMAKE_FLAGS) > $(FUZZ_BUILD).configure.log 2>&1 || \
	  { cat $(FUZZ_BUILD).configure.log; exit 1; }
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target holistic_fuzzers

fuzz: fuzz-build
	@scripts/run-fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

# ASan + UBSan over the whole suite (build-asan), then TSan over the threaded parts
# (build-tsan: batch and bench); scripts/sanitize says which tests and why.
sanitize:
	@scripts/sanitize

clean:
	rm -rf $(BUILD) $(BUILD).configure.log out
