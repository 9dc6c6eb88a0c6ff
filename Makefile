# flatchute: the user interface of the project. `make figures` and `make test` do their own set-up.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all build programs test deps clean help client-deps test-clients

## all: the same as build
all: build

# Configure; when CMake cannot find a library, install the missing Debian packages and retry.
$(BUILD)/CMakeCache.txt:
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null 2>$(BUILD).configure.log || \
	  { echo "configure failed; installing missing Debian packages"; pipeline/install-deps.sh && \
	    cmake -S . -B $(BUILD) $(CMAKE_FLAGS); }
	@rm -f $(BUILD).configure.log

## build: configure (installing missing Debian packages) and compile into BUILD (default build/)
build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

## programs: only the programs (flatchute-sim, -analyze, -fit, -bond-order, -export): what figures, campaigns and audits run
programs: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target flatchute-sim flatchute-analyze flatchute-fit flatchute-bond-order flatchute-export

## deps: install the Debian packages the build needs
deps:
	pipeline/install-deps.sh

# The tests draw figures and read HDF5 from Python (Debian's /usr/bin/python3 with matplotlib, numpy, h5py).
## test: build and run every test through CTest (the smoke pipeline, its audit and the check included)
test: build figure-deps client-deps
	cd $(BUILD) && OMP_NUM_THREADS=1 ctest --output-on-failure -j $(JOBS)

## client-deps: install LAMMPS, ASE and pyld, the programs the tests open our files with
client-deps:
	@pipeline/install-deps.sh --clients

## test-clients: the tests that open our files with LAMMPS, ASE, pyld and ParaView (installing them all)
test-clients: build client-deps
	@pipeline/install-deps.sh --paraview
	cd $(BUILD) && ctest --output-on-failure -L clients

include pipeline/pipeline.mk

## clean: remove BUILD
clean:
	rm -rf $(BUILD)

## help: this list
help:
	@grep -h '^## ' $(MAKEFILE_LIST) | sed 's/^## //' | awk '{i = index($$0, ": "); printf "  %-18s %s\n", substr($$0, 1, i - 1), substr($$0, i + 2)}'

