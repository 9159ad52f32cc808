# The whole set-up is here: `make run` and `make test` install what is missing, build and go.
BUILD ?= build
PORT ?= 8080
HOST ?= 127.0.0.1
JOBS ?= $(shell nproc)
# Extra configure options, e.g. -DBOLYAI_MARCH=x86-64-v2 for binaries that run on other CPUs (Dockerfile).
CMAKE_FLAGS ?=
WEB_SOURCES := $(shell find web/src web/index.html web/vite.config.ts web/tsconfig.json -type f 2>/dev/null)

.PHONY: all deps test-deps build web test unit-tests web-tests e2e-tests run render bench bench-accuracy references clean

all: build

deps:
	@bash scripts/install-deps.sh

test-deps:
	@bash scripts/install-deps.sh --test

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

# Renders the default scene to an image, no browser needed.
render: build
	@mkdir -p $(BUILD)/out
	@$(BUILD)/bolyai render scenes/thesis/1-3d-portal.json --out $(BUILD)/out/default.png --size 800x600
	@echo "$(abspath $(BUILD)/out/default.png)"

# Timed numbers live here, never in tests: medians over a camera path per scene, side by side
# with the bare Embree ray budget measured in the same run.
bench: build
	$(BUILD)/bolyai bench --scenes scenes --out bench/results.json

# Run time against error: every quality knob swept from the server's defaults, for the fixed views
# of tests/references/views.json, against reference renders cached in $(BUILD)/accuracy-references
# (rendered again when the executable or a scene changes). Writes bench/accuracy.json and one plot
# per scene in bench/accuracy/.
bench-accuracy: build
	$(BUILD)/bolyai bench-accuracy --views tests/references/views.json --out bench/accuracy.json \
		--plots bench/accuracy --cache $(BUILD)/accuracy-references

# Rewrites the stored reference images from the current renderer. Only after looking at the
# new images and deciding the change is right; see tests/references/README.md.
references: build
	BOLYAI_UPDATE_REFERENCES=1 $(BUILD)/tests/bolyai_unit_tests --gtest_filter='References*'

clean:
	rm -rf $(BUILD) web/dist web/node_modules
