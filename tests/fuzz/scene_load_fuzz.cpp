// The scene loader on arbitrary scene files: it must return a scene or an error, never crash.
// The scratch directory holds a small closed OBJ, so that inputs naming "cube.obj" reach the
// OBJ path of the loader too.
#include <cstdint>

#include "fuzz_files.h"
#include "scene/load.h"

namespace {

constexpr const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool prepared = (bolyai::fuzz::write_scratch("cube.obj", kCubeObj), true);
    (void)prepared;
    auto path = bolyai::fuzz::write_scratch("scene.json", bolyai::fuzz::as_text(data, size));
    auto scene = bolyai::load_scene(path);
    (void)scene;
    return 0;
}
