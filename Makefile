# The whole set-up is here: `make run` and `make test` install what is missing, build and go.
BUILD ?= build
PORT ?= 8080
HOST ?= 127.0.0.1
JOBS ?= $(shell nproc)
# Extra configure options, e.g. -DBOLYAI_MARCH=x86-64-v2 for binaries that run on other CPUs (Dockerfile).
CMAKE_FLAGS ?=
WEB_SOURCES := $(shell find web/src web/index.html web/vite.config.ts web/tsconfig.json -type f 2>/dev/null)

.PHONY: all deps test-deps fuzz-deps build web test unit-tests web-tests e2e-tests live-fuzz-short run thesis render bench bench-accuracy references fuzz live-fuzz soak stress clean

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

# The short live fuzz last (a recipe, not a prerequisite, so that -j does not start it beside the others).
test: test-deps unit-tests web-tests e2e-tests
	@$(MAKE) --no-print-directory live-fuzz-short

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

# make fuzz: the parser targets, then the live server.
fuzz: fuzz-parsers live-fuzz

.PHONY: fuzz-parsers
fuzz-parsers: fuzz-deps $(FUZZ_BUILD)/build.ninja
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

# The live server under AddressSanitizer and UndefinedBehaviorSanitizer (tests/fuzz/README.md, "The
# live server"): `bolyai serve` built in $(ASAN_BUILD)/ (Debian's Embree stays uninstrumented), the
# live fuzzer and the soak in $(LIVE_BUILD)/. The fuzzer starts and stops its own server; a seed is
# printed at the start (FUZZ_SEED=N replays one). make test runs it for LIVE_FUZZ_SHORT_SECONDS,
# make fuzz for FUZZ_SECONDS.
ASAN_BUILD ?= build-asan
LIVE_BUILD ?= build-live
# Assertions stay on (no NDEBUG); -g1 keeps file:line in the reports' stacks.
SANITIZE := -fsanitize=address,undefined -fno-omit-frame-pointer
ASAN_OPTIMIZE := -O2 -g1
LIVE_FUZZ_SHORT_SECONDS ?= 60
FUZZ_SEED ?=
LIVE_FUZZ = $(LIVE_BUILD)/bolyai_live_fuzz --server $(ASAN_BUILD)/bolyai --scenes scenes --web web/dist \
	--server-log $(LIVE_BUILD)/server.log --trace $(LIVE_BUILD)/actions.log $(if $(FUZZ_SEED),--seed $(FUZZ_SEED))

$(ASAN_BUILD)/build.ninja: CMakeLists.txt
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF \
		-DCMAKE_C_FLAGS="$(SANITIZE)" -DCMAKE_CXX_FLAGS="$(SANITIZE)" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
		-DCMAKE_C_FLAGS_RELWITHDEBINFO="$(ASAN_OPTIMIZE)" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_OPTIMIZE)" $(CMAKE_FLAGS)

$(LIVE_BUILD)/build.ninja: tests/fuzz/live/CMakeLists.txt
	cmake -S tests/fuzz/live -B $(LIVE_BUILD) -G Ninja

.PHONY: asan-server live-tools
asan-server: deps $(ASAN_BUILD)/build.ninja
	cmake --build $(ASAN_BUILD) -j $(JOBS) --target bolyai

live-tools: deps $(LIVE_BUILD)/build.ninja
	cmake --build $(LIVE_BUILD) -j $(JOBS)

live-fuzz-short: asan-server live-tools web
	$(LIVE_FUZZ) --seconds $(LIVE_FUZZ_SHORT_SECONDS)

live-fuzz: asan-server live-tools web
	$(LIVE_FUZZ) --seconds $(FUZZ_SECONDS)

# The soak under churn (tests/fuzz/README.md, "The soak"): SOAK_SECONDS of viewers joining,
# switching scenes, stalling and leaving around three that stay, against the release server.
SOAK_SECONDS ?= 600
soak: build live-tools
	$(LIVE_BUILD)/bolyai_soak --server $(BUILD)/bolyai --scenes scenes --web web/dist --seconds $(SOAK_SECONDS)

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(ASAN_BUILD) $(LIVE_BUILD) web/dist web/node_modules
