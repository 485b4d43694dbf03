# Quick start:  make demo   (installs dependencies, builds, runs the pipeline on the
#                            bundled example, writes outputs to out/demo)
#               make test   (builds and runs every test)
#               make python (the Python package in build/python: PYTHONPATH=build/python)
#               make install PREFIX=/usr/local  (tool, libraries, headers, CMake package)
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
PREFIX ?= /usr/local

.PHONY: all deps configure build test bench demo python install clean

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

clean:
	rm -rf $(BUILD) $(BUILD).configure.log out
