# shearzone — top-level entry points. Every target installs missing Debian
# packages first (scripts/install-deps.sh is idempotent and fast when done).
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
DEMO_DIR ?= runs/demo

.PHONY: all deps build demo test test-fast test-python test-asan fuzz bench clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/shearzone run --out $(DEMO_DIR) --force
	./$(BUILD)/shearzone plot $(DEMO_DIR)
	@echo "demo: results, VTU snapshots (open $(DEMO_DIR)/snapshots.pvd in ParaView) and figures in $(DEMO_DIR)/"

# The whole suite: unit + physics tests (Release), the Python package's tests
# (pytest, docs/python.md), the same unit tests under
# ASan+UBSan (tests named *Slow* are skipped there: too slow instrumented), and a bounded libFuzzer run of the config loader.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-python
	@$(MAKE) --no-print-directory test-asan
	@$(MAKE) --no-print-directory fuzz

test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-python

# python/tests against $(BUILD) (pytest's "no tests collected" passes: scripts/run-pytest.sh).
test-python: build
	@bash scripts/run-pytest.sh $(BUILD)

test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DSHZ_SANITIZE=ON > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -E "Slow"

fuzz: deps
	@bash scripts/run-fuzz.sh

bench: build
	./$(BUILD)/bench_shear_cell

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) build-fuzz
