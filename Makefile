# The whole set-up is here: `make run` and `make test` install what is missing, build and go.
BUILD ?= build
DEFAULT_SCENE ?= scenes/thesis/1-3d-portal.json
JOBS ?= $(shell nproc)

.PHONY: all deps build test run references clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/build.ninja: CMakeLists.txt | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Until the streaming server exists, "run" renders the default scene to an image.
run: build
	@mkdir -p $(BUILD)/out
	@$(BUILD)/bolyai render $(DEFAULT_SCENE) --out $(BUILD)/out/default.png --size 800x600
	@echo "Rendered $(DEFAULT_SCENE): $(abspath $(BUILD)/out/default.png)"

# Rewrites the stored reference images from the current renderer. Only after looking at the
# new images and deciding the change is right; see tests/references/README.md.
references: build
	BOLYAI_UPDATE_REFERENCES=1 $(BUILD)/tests/bolyai_unit_tests --gtest_filter='References*'

clean:
	rm -rf $(BUILD)
