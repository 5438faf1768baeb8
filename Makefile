# ConeScope quick start (see README.md):
#   make run    installs what is missing, builds, opens the workbench GUI on the demo scene;
#               with no display (DISPLAY unset, or the window cannot open) it renders the demo
#               scene headless instead (conescope run $(RUN_ARGS))
#   make test   installs what is missing, builds, runs the whole test suite
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
RUN_ARGS ?= --scene demo --out out/demo
GUI_ARGS ?= --scene demo

.PHONY: run test build deps configure clean update-capture-references

deps:
	@bash .ci/install-deps

$(BUILD_DIR)/CMakeCache.txt:
	@bash .ci/install-deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONESCOPE_WERROR=ON

configure: $(BUILD_DIR)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# `conescope gui` exits 1 when it cannot open a window; that, or no DISPLAY, falls back to `run`.
run: build
	@if [ -n "$$DISPLAY" ] && $(BUILD_DIR)/conescope gui $(GUI_ARGS); then :; else \
	  echo "make run: no window (DISPLAY='$$DISPLAY'); rendering headless: conescope run $(RUN_ARGS)"; \
	  echo "make run: for the GUI without a screen: xvfb-run -a $(BUILD_DIR)/conescope gui"; \
	  $(BUILD_DIR)/conescope run $(RUN_ARGS); fi

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD_DIR)

# Re-records the expected outputs of the sample captures the tests replay, after a change
# that alters them on purpose (never run by `make test`).
update-capture-references: build
	for f in captures/samples/*.capture; do $(BUILD_DIR)/conescope replay $$f --update-reference || exit 1; done
