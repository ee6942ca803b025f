# Entry points of the ASV stack on a fresh Debian 12 machine (run as root or with sudo):
#   make demo   install what is missing, build, run the main job on the default mission -> results/
#   make check  the whole suite as CI runs it: make test, then the unit tests under ASan + UBSan
#   make test   install what is missing, build, lint, run every test (non-zero exit on any failure)
#   make bench  build and print the benchmark figures
#   make bench-peers  the stack against small_gicp, kiss-icp and laser_geometry on the same clouds
#               and scans: one table of time ratios -> build/bench/peers.md (peers from PyPI/Debian)
#   make sanitize / make fuzz  core unit tests under ASan+UBSan / libFuzzer targets (fuzz/)
#   make soak   SOAK_HOURS (default 2) simulated hours through the headless pipeline, memory sampled
#   make seeds  the shore map on many seeds and chains, scored against the scene truth -> results/seeds
# The repository root is the catkin source space; build/ and devel/ are outputs (git-ignored).
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
ROOT := $(CURDIR)
BUILD := $(ROOT)/build
DEVEL := $(ROOT)/devel
RESULTS ?= $(ROOT)/results
JOBS ?= $(shell nproc)
# Debian's python3 must come first: the machine's default python3 lacks catkin_pkg.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ASV_SHARED_DIR ?= $(abspath $(ROOT)/../shared)
CATKIN_ARGS := --source $(ROOT) --build $(BUILD) -DCATKIN_DEVEL_PREFIX=$(DEVEL) \
  -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
# setup.bash reads unset variables, so -u is off while it runs.
WITH_ENV := set +u && source $(DEVEL)/setup.bash &&

.PHONY: all deps build lint test check demo bench bench-peers soak seeds sanitize fuzz format clean

all: build

deps:
	$(ROOT)/tools/install_deps.sh

build: deps
	mkdir -p $(BUILD) $(DEVEL)
	touch $(BUILD)/CATKIN_IGNORE $(DEVEL)/CATKIN_IGNORE
	catkin_make $(CATKIN_ARGS) -j$(JOBS)

lint: deps
	$(ROOT)/tools/lint.sh

test: build lint
	cmake --build $(BUILD) --target tests -- -j$(JOBS)
	cd $(BUILD) && $(WITH_ENV) ctest --output-on-failure --timeout 1500 -j$(JOBS)

# The whole suite (what .ci/run calls): every test, then the unit tests again under the sanitizers.
check: test sanitize

demo: build
	$(WITH_ENV) $(ROOT)/tools/run_demo.sh $(RESULTS)

bench: build
	$(WITH_ENV) $(ROOT)/tools/run_benchmarks.sh

# Peers installed into build/peers-venv (pinned small_gicp, kiss-icp); rounds interleave the stack
# and the peers, so only the ratios within one run count (BENCH_PEERS_ARGS=--rounds N).
BENCH_PEERS_ARGS ?=
bench-peers: build
	$(WITH_ENV) $(ROOT)/tools/bench_peers.sh $(BENCH_PEERS_ARGS)

# SEEDS_ARGS=--quick: two seeds and one chain only.
SEEDS_ARGS ?=
seeds: build
	$(WITH_ENV) /usr/bin/python3 $(ROOT)/tools/run_seeds.py $(RESULTS)/seeds $(SEEDS_ARGS)

SOAK_HOURS ?= 2
soak: build
	$(WITH_ENV) $(ROOT)/tools/run_soak.sh $(RESULTS)/soak $(SOAK_HOURS)

# The ROS-free cores' unit tests (CMake: asv_sanitized_gtest) under AddressSanitizer +
# UndefinedBehaviorSanitizer, in their own build space; only what those tests link is built. They
# share no files or ports, so they run in parallel.
SAN_BUILD := $(ROOT)/build_sanitize
SAN_DEVEL := $(ROOT)/devel_sanitize
# -O1 with line tables only: the stack traces ASan prints keep file:line, and the Eigen/PCL-heavy
# cores compile ~3x faster than at -O2 -g (map_maintainer.cpp: 23 s vs 66 s), which was most of CI.
SAN_OPT_FLAGS := -O1 -g1 -DNDEBUG
sanitize: deps
	mkdir -p $(SAN_BUILD) $(SAN_DEVEL)
	touch $(SAN_BUILD)/CATKIN_IGNORE $(SAN_DEVEL)/CATKIN_IGNORE
	catkin_make --source $(ROOT) --build $(SAN_BUILD) -DCATKIN_DEVEL_PREFIX=$(SAN_DEVEL) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SAN_OPT_FLAGS)" \
	  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
	  -DASV_SANITIZE=address,undefined -j$(JOBS) asv_sanitized_tests
	cd $(SAN_BUILD) && set +u && source $(SAN_DEVEL)/setup.bash && \
	  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -L sanitize -j$(JOBS)

# libFuzzer targets (fuzz/): the map loader, the strict config loaders, the scan + encoder path.
FUZZ_SECONDS ?= 180
fuzz:
	dpkg-query -W clang libclang-rt-14-dev >/dev/null 2>&1 || \
	  { apt-get update -q && apt-get install -y -q --no-install-recommends clang libclang-rt-14-dev; }
	$(ROOT)/fuzz/run_fuzzers.sh $(FUZZ_SECONDS)

format:
	git ls-files --cached --others --exclude-standard '*.cpp' '*.h' | xargs -r clang-format -i

clean:
	rm -rf $(BUILD) $(DEVEL) $(SAN_BUILD) $(SAN_DEVEL) $(ROOT)/CMakeLists.txt
