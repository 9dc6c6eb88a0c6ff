# flatchute: the user interface of the project. `make figures` and `make test` do their own set-up.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all build test deps clean

all: build

# Configure; when CMake cannot find a library, install the missing Debian packages and retry.
$(BUILD)/CMakeCache.txt:
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null 2>$(BUILD).configure.log || \
	  { echo "configure failed; installing missing Debian packages"; pipeline/install-deps.sh && \
	    cmake -S . -B $(BUILD) $(CMAKE_FLAGS); }
	@rm -f $(BUILD).configure.log

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

deps:
	pipeline/install-deps.sh

# The tests draw figures and read HDF5 from Python (Debian's /usr/bin/python3 with matplotlib, numpy, h5py).
test: build figure-deps
	cd $(BUILD) && OMP_NUM_THREADS=1 ctest --output-on-failure -j $(JOBS)

include pipeline/pipeline.mk

clean:
	rm -rf $(BUILD)
