# The whole set-up is here: `make run` and `make test` install what is missing, build and go.
BUILD ?= build
PORT ?= 8080
HOST ?= 127.0.0.1
JOBS ?= $(shell nproc)
# Extra configure options, e.g. -DBOLYAI_MARCH=x86-64-v2 for binaries that run on other CPUs (Dockerfile).
CMAKE_FLAGS ?=
WEB_SOURCES := $(shell find web/src web/index.html web/vite.config.ts web/tsconfig.json -type f 2>/dev/null)

.PHONY: all deps test-deps fuzz-deps build web test unit-tests web-tests e2e-tests run thesis render bench bench-accuracy references fuzz stress clean

all: build

deps:
	@bash scripts/install-deps.sh

test-deps:
	@bash scripts/install-deps.sh --test

fuzz-deps:
	@bash scripts/install-deps.sh --fuzz

$(BUILD)/build.ninja: CMakeLists.txt
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

# npm ci only when the lock file changed; the client rebuilds when its sources change.
web/node_modules/.package-lock.json: web/package-lock.json
	npm --prefix web ci --no-audit --no-fund
	@touch $@

web/dist/index.html: web/node_modules/.package-lock.json $(WEB_SOURCES)
	npm --prefix web run build

web: deps web/dist/index.html

build: deps $(BUILD)/build.ninja web
	cmake --build $(BUILD) -j $(JOBS)

unit-tests: test-deps build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

web-tests: build
	npm --prefix web test

e2e-tests: test-deps build
	BOLYAI_BINARY=$(abspath $(BUILD)/bolyai) node tests/e2e/run.mjs

test: test-deps unit-tests web-tests e2e-tests

run: build
	$(BUILD)/bolyai serve --host $(HOST) --port $(PORT) --scenes scenes --web web/dist

# How many walking 800x600 viewers one instance sustains at >= 20 fps each (a server of its own on
# loopback, viewers stepped up until one falls behind; about two minutes); writes bench/load.json.
.PHONY: load
load: build
	$(BUILD)/bolyai load --scenes scenes --web web/dist --out bench/load.json

# The thesis' own eight scenes, imported from its resources folder as it ships (THESIS_RESOURCES,
# ../shared/thesis-resources by default) into scenes/imported/, which the server's menu lists
# beside the authored scenes (the folder is not in git).
THESIS_RESOURCES ?= ../shared/thesis-resources
thesis: build
	$(BUILD)/bolyai import-thesis $(THESIS_RESOURCES) --out scenes/imported

# Renders the default scene to an image, no browser needed.
render: build
	@mkdir -p $(BUILD)/out
	@$(BUILD)/bolyai render scenes/thesis/1-3d-portal.json --out $(BUILD)/out/default.png --size 800x600
	@echo "$(abspath $(BUILD)/out/default.png)"

# Timed numbers live here, never in tests: medians over a camera path per scene, side by side
# with the bare Embree ray budget measured in the same run.
bench: build
	$(BUILD)/bolyai bench --scenes scenes --out bench/results.json
	$(BUILD)/bolyai bench-scale --scenes scenes --out bench/scale.json

# How set-up, frame time and memory grow: generated scenes of 10^2 to 10^6 triangles (a terrain and
# UV spheres with a portal and three shadowed lights), the bunny and Spot, and the crossing limit
# from 1 to 64; writes bench/scale.json, bench/scale.md and bench/scale/ (plots, first frames).
.PHONY: bench-scale
bench-scale: build
	$(BUILD)/bolyai bench-scale --scenes scenes --out bench/scale.json

# Run time against error: every quality knob swept from the server's defaults, for the fixed views
# of tests/references/views.json, against reference renders cached in $(BUILD)/accuracy-references
# (rendered again when the scene file, the view or the reference settings change, or the revision
# constant in server/bench/accuracy.cpp). Writes bench/accuracy.json and one plot per scene in
# bench/accuracy/. SCENE=<file stem> sweeps that scene only and writes $(BUILD)/accuracy-<stem>.json
# and $(BUILD)/accuracy-<stem>/, leaving the full run's report alone.
SCENE ?=
ACCURACY_OUT := $(if $(SCENE),$(BUILD)/accuracy-$(SCENE),bench/accuracy)
bench-accuracy: build
	$(BUILD)/bolyai bench-accuracy --views tests/references/views.json --out $(ACCURACY_OUT).json \
		--plots $(ACCURACY_OUT) --cache $(BUILD)/accuracy-references $(if $(SCENE),--scene $(SCENE))

# Rewrites the stored reference images from the current renderer. Only after looking at the
# new images and deciding the change is right; see tests/references/README.md.
references: build
	BOLYAI_UPDATE_REFERENCES=1 $(BUILD)/tests/bolyai_unit_tests --gtest_filter='References*'

# The stress suites (tests named Stress*) with their long counts (minutes); `make test` runs the
# same tests with bounded counts.
stress: build
	BOLYAI_STRESS=long ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -R Stress

# libFuzzer targets (tests/fuzz/README.md), each run for FUZZ_SECONDS from the seed corpus in
# the repository; new inputs collect in build-fuzz/corpus/, a crash stops the run and is kept in
# build-fuzz/crashes/.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := scene_load obj_mtl thesis_import protocol

$(FUZZ_BUILD)/build.ninja: tests/fuzz/CMakeLists.txt | fuzz-deps
	CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B $(FUZZ_BUILD) -G Ninja

fuzz: fuzz-deps $(FUZZ_BUILD)/build.ninja
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@mkdir -p $(FUZZ_BUILD)/crashes
	@for target in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$target; \
	  echo "fuzz: $$target for $(FUZZ_SECONDS) s"; \
	  $(FUZZ_BUILD)/fuzz_$$target -max_total_time=$(FUZZ_SECONDS) -timeout=30 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/crashes/$$target- \
	    $(FUZZ_BUILD)/corpus/$$target tests/fuzz/corpus/$$target 2>$(FUZZ_BUILD)/$$target.log \
	    || { tail -n 60 $(FUZZ_BUILD)/$$target.log; echo "fuzz: $$target failed; the input is in $(FUZZ_BUILD)/crashes/"; exit 1; }; \
	  grep -E '^stat::number_of_executed_units|^#[0-9]+ *DONE' $(FUZZ_BUILD)/$$target.log | tail -n 2; \
	done

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) web/dist web/node_modules
