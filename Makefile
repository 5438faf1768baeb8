# ConeScope quick start (see README.md):
#   make run    installs what is missing, builds, opens the workbench GUI on the demo scene;
#               with no display (DISPLAY unset, or the window cannot open) it renders the demo
#               scene headless instead (conescope run $(RUN_ARGS))
#   make test   installs what is missing, builds, runs the whole test suite
#   make test-sanitize  the same suite built with AddressSanitizer and UBSan, in build-sanitize/
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
RUN_ARGS ?= --scene demo --out out/demo
GUI_ARGS ?= --scene demo

.PHONY: run test build deps configure clean update-capture-references test-sanitize build-sanitize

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

# The whole suite again, built with -fsanitize=address,undefined (CONESCOPE_SANITIZE in
# CMakeLists.txt) in its own folder, so it never dirties $(BUILD_DIR). A finding aborts the
# process (ASan always; UBSan is built with -fno-sanitize-recover) with SANITIZE_EXITCODE, an
# exit status no conescope command uses, so a test that expects exit 1 or 2 still fails on one.
# Skipped (SANITIZE_SKIP, a ctest -E regex):
#   capture_fuzz: it builds and runs its own clang ASan+UBSan fuzzer; a second copy adds
#                 minutes and checks nothing new.
#   quality_light_tests: six 40-frame quality runs whose figures `make test` checks; under
#                 ASan they outrun any timeout, and quality_cli_tests runs the same code.
SANITIZE_DIR ?= build-sanitize
SANITIZE_SKIP ?= ^(capture_fuzz|quality_light_tests)$$
SANITIZE_EXITCODE ?= 86
SANITIZE_ENV = \
  ASAN_OPTIONS=halt_on_error=1:exitcode=$(SANITIZE_EXITCODE) \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=$(SANITIZE_EXITCODE) \
  LSAN_OPTIONS=suppressions=$(CURDIR)/.ci/lsan.supp:print_suppressions=0

$(SANITIZE_DIR)/CMakeCache.txt:
	@bash .ci/install-deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONESCOPE_WERROR=ON -DCONESCOPE_SANITIZE=ON

build-sanitize: deps $(SANITIZE_DIR)/CMakeCache.txt
	cmake --build $(SANITIZE_DIR) -j $(JOBS)

test-sanitize: build-sanitize
	cd $(SANITIZE_DIR) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR)

# Re-records the expected outputs of the sample captures the tests replay, after a change
# that alters them on purpose (never run by `make test`).
update-capture-references: build
	for f in captures/samples/*.capture; do $(BUILD_DIR)/conescope replay $$f --update-reference || exit 1; done
