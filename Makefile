# ConeScope quick start (see README.md):
#   make run    installs what is missing, builds, renders the built-in demo scene
#   make test   installs what is missing, builds, runs the whole test suite
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
RUN_ARGS ?= --scene demo --out out/demo

.PHONY: run test build deps configure clean

deps:
	@bash .ci/install-deps

$(BUILD_DIR)/CMakeCache.txt:
	@bash .ci/install-deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONESCOPE_WERROR=ON

configure: $(BUILD_DIR)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/conescope run $(RUN_ARGS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD_DIR)
