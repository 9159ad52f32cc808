// One test per class of scene-loading error: each message must say where and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "image/image.h"
#include "scene/load.h"

namespace bolyai {
namespace {

class SceneErrors : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("bolyai-scene-errors-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    std::filesystem::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    // A valid scene with one extra piece of JSON spliced into the top-level object.
    std::string load_error(const std::string& extra, const std::string& objects = kFloor) {
        auto path = write("scene.json", R"({"format": "bolyai-scene/1", "name": "t", "materials": {"grey": {}},
            "objects": )" + objects + extra + "}");
        auto scene = load_scene(path);
        EXPECT_FALSE(scene.ok()) << "expected an error for: " << extra;
        return scene.ok() ? "" : scene.error();
    }
    static constexpr const char* kFloor = R"([{"mesh": {"quad": {"min": [-1, 0, -1], "max": [1, 0, 1]}}, "material": "grey"}])";
    std::filesystem::path dir_;
};

#define EXPECT_CONTAINS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

TEST_F(SceneErrors, ValidSceneLoads) {
    auto path = write("scene.json", R"({"format": "bolyai-scene/1", "name": "t", "materials": {"grey": {}},
        "objects": )" + std::string(kFloor) + "}");
    auto scene = load_scene(path);
    ASSERT_TRUE(scene.ok()) << scene.error();
    EXPECT_EQ(scene->objects.size(), 1u);
}

// "hint" (what to try, for the page's start card) is text and changes nothing that renders.
TEST_F(SceneErrors, HintIsText) {
    auto path = write("scene.json", R"({"format": "bolyai-scene/1", "name": "t", "hint": "Walk round the cube.",
        "materials": {"grey": {}}, "objects": )" + std::string(kFloor) + "}");
    auto scene = load_scene(path);
    ASSERT_TRUE(scene.ok()) << scene.error();
    EXPECT_CONTAINS(load_error(R"(, "hint": 3)"), "at /hint: expected a string, got");
}

TEST_F(SceneErrors, MissingSceneFile) {
    auto scene = load_scene(dir_ / "nowhere.json");
    ASSERT_FALSE(scene.ok());
    EXPECT_CONTAINS(scene.error(), "nowhere.json: cannot open the scene file");
}

TEST_F(SceneErrors, InvalidJsonNamesLineAndColumn) {
    auto path = write("scene.json", "{\n  \"format\": \"bolyai-scene/1\",\n  \"name\": ,\n}");
    auto scene = load_scene(path);
    ASSERT_FALSE(scene.ok());
    EXPECT_CONTAINS(scene.error(), "scene.json:3:");
    EXPECT_CONTAINS(scene.error(), "invalid JSON");
}

TEST_F(SceneErrors, MissingMeshFile) {
    std::string error = load_error("", R"([{"mesh": {"obj": "missing.obj"}, "material": "grey"}])");
    EXPECT_CONTAINS(error, "at /objects/0/mesh/obj: file not found");
    EXPECT_CONTAINS(error, "missing.obj");
}

TEST_F(SceneErrors, UnknownKey) {
    std::string error = load_error(R"(, "lights": [{"type": "point", "position": [0, 1, 0], "intensity": 1, "radius": 2}])");
    EXPECT_CONTAINS(error, "at /lights/0: unknown field 'radius'; expected one of: type, position, intensity, colour");
}

TEST_F(SceneErrors, NonFiniteNumber) {
    std::string error = load_error(R"(, "floor_y": 1e999)");
    EXPECT_CONTAINS(error, "scene.json: number overflow parsing '1e999'; expected finite numbers");
    EXPECT_CONTAINS(load_error(R"(, "lights": [{"type": "point", "position": [0, 1, 0], "intensity": -1e308}])"),
                    "at /lights/0/intensity: expected a number of at least 0");
}

// Finite as doubles but kept as floats, where they would turn infinite (a light at infinity).
TEST_F(SceneErrors, BeyondFloatRange) {
    EXPECT_CONTAINS(load_error(R"(, "lights": [{"type": "point", "position": [1e39, 1, 0], "intensity": 1}])"),
                    "at /lights/0/position: expected a number of at most 3.4e38 in size (float range), got [1e+39,1,0]");
    EXPECT_CONTAINS(load_error(R"(, "lights": [{"type": "distant", "direction": [0, -1, 0], "intensity": 1e300}])"),
                    "at /lights/0/intensity: expected a number of at most 3.4e38 in size (float range)");
    EXPECT_CONTAINS(load_error(R"(, "ambient": [0, 1e40, 0])"), "at /ambient: expected a number of at most 3.4e38");
}

TEST_F(SceneErrors, NegativeSize) {
    EXPECT_CONTAINS(load_error(R"(, "eye_height": -5)"), "at /eye_height: expected a number greater than 0, got -5");
    std::string error = load_error("", R"([{"mesh": {"box": {"min": [0, 0, 0], "max": [1, -1, 1]}}, "material": "grey"}])");
    EXPECT_CONTAINS(error, "at /objects/0/mesh/box/max: expected max >= min in every coordinate (y)");
}

TEST_F(SceneErrors, WrongType) {
    EXPECT_CONTAINS(load_error(R"(, "ambient": "dim")"), "at /ambient: expected an array of 3 numbers, got \"dim\"");
}

TEST_F(SceneErrors, UnknownMaterial) {
    std::string error = load_error("", R"([{"mesh": {"quad": {"min": [0, 0, 0], "max": [1, 0, 1]}}, "material": "gold"}])");
    EXPECT_CONTAINS(error, "at /objects/0/material: no material named 'gold' in /materials");
}

// Degenerate triangles are dropped with a warning (obj_test.cpp); a mesh of nothing else is an error.
TEST_F(SceneErrors, ObjOfDegenerateTrianglesOnly) {
    write("sliver.obj", "# a sliver\nv 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    std::string error = load_error("", R"([{"mesh": {"obj": "sliver.obj"}, "material": "grey"}])");
    EXPECT_CONTAINS(error, "sliver.obj: every face has zero area");
}

TEST_F(SceneErrors, NonFiniteTextureCoordinateInObjNamesTheLine) {
    write("wild.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1e999 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    std::string error = load_error("", R"([{"mesh": {"obj": "wild.obj"}, "material": "grey"}])");
    EXPECT_CONTAINS(error, "wild.obj:7: a texture coordinate is not finite");
}

TEST_F(SceneErrors, TooManyTextures) {
    std::string textures;
    for (int i = 0; i < 65; ++i) textures += (i ? ", " : "") + ("\"t" + std::to_string(i) + "\": {\"procedural\": \"checker\", \"size\": 8}");
    EXPECT_CONTAINS(load_error(", \"textures\": {" + textures + "}"), "at /textures: expected at most 64 textures, got 65");
}

TEST_F(SceneErrors, TextureTooLargeIsRefusedBeforeItIsDecoded) {
    // Only a PNG's signature and header, claiming 4097 x 4097 pixels: no pixel data to decode,
    // so the size itself must be what is refused.
    const unsigned char header[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                    0, 0, 0x10, 0x01, 0, 0, 0x10, 0x01, 8, 2, 0, 0, 0, 0, 0, 0, 0};
    std::ofstream(dir_ / "huge.png", std::ios::binary).write(reinterpret_cast<const char*>(header), sizeof header);
    std::string error = load_error(R"(, "textures": {"huge": {"file": "huge.png"}})");
    EXPECT_CONTAINS(error, "at /textures/huge/file:");
    EXPECT_CONTAINS(error, "huge.png: the image is 4097x4097 pixels; expected at most 16384 a side and 16777216 in all");
}

TEST_F(SceneErrors, TextureWiderThanTheLimit) {
    ASSERT_TRUE(write_image(dir_ / "wide.png", Image8(16385, 1, 3)).ok());
    EXPECT_CONTAINS(load_error(R"(, "textures": {"wide": {"file": "wide.png"}})"), "the image is 16385x1 pixels");
}

TEST_F(SceneErrors, ObjIndexOutOfRange) {
    write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    EXPECT_CONTAINS(load_error("", R"([{"mesh": {"obj": "bad.obj"}, "material": "grey"}])"), "bad.obj:4: vertex 9 does not exist (the file has 3)");
}

TEST_F(SceneErrors, ZeroAxis) {
    std::string error = load_error(R"(, "regions": [{"kind": "warped", "mesh": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}},
        "axis": [0, 0, 0], "mode": "compressed", "intensity": 3}])");
    EXPECT_CONTAINS(error, "at /regions/0/axis: expected a non-zero axis");
}

TEST_F(SceneErrors, RegionMeshNotClosed) {
    std::string error = load_error(R"(, "regions": [{"kind": "scaling", "mesh": {"box": {"min": [0, 0, 0], "max": [1, 1, 1], "omit": ["+z"]}},
        "axis": [0, 0, -1], "final_size": 0.3, "length": 1, "ceiling": 2}])");
    EXPECT_CONTAINS(error, "at /regions/0/mesh: the region's mesh is not closed");
}

TEST_F(SceneErrors, OverlappingWarpedRegions) {
    std::string error = load_error(R"(, "regions": [
        {"kind": "warped", "mesh": {"box": {"min": [0, 0, 0], "max": [2, 2, 2]}}, "axis": [0, 0, 1], "mode": "compressed", "intensity": 2},
        {"kind": "warped", "mesh": {"box": {"min": [1, 1, 1], "max": [3, 3, 3]}}, "axis": [0, 0, 1], "mode": "stretched", "intensity": 0.5}])");
    EXPECT_CONTAINS(error, "at /regions/1: this warped region overlaps the warped region at /regions/0");
}

TEST_F(SceneErrors, OverlappingRotatingRegionsAreAllowed) {
    auto path = write("scene.json", R"({"format": "bolyai-scene/1", "name": "t", "materials": {"grey": {}},
        "objects": )" + std::string(kFloor) + R"(, "regions": [
        {"kind": "rotating", "mesh": {"box": {"min": [0, 0, 0], "max": [2, 2, 2]}}, "axis": [0, 0, -1], "angle_deg": 300, "body_axis": [0, 1, 0], "length": 2},
        {"kind": "rotating", "mesh": {"box": {"min": [0, 0, 0], "max": [2, 2, 2]}}, "axis": [-1, 0, 0], "angle_deg": 300, "body_axis": [0, 1, 0], "length": 2}]})");
    auto scene = load_scene(path);
    ASSERT_TRUE(scene.ok()) << scene.error();
    EXPECT_EQ(scene->regions.size(), 2u);
}

TEST_F(SceneErrors, PortalNeedsOneForm) {
    std::string error = load_error(R"(, "portals": [{"mesh": {"quad": {"min": [0, 0, 0], "max": [1, 1, 0]}}, "centre": [0, 0, 0]}])");
    EXPECT_CONTAINS(error, "at /portals/0: missing required field 'exit'");
    error = load_error(R"(, "portals": [{"mesh": {"quad": {"min": [0, 0, 0], "max": [1, 1, 0]}}}])");
    EXPECT_CONTAINS(error, "at /portals/0: expected either 'centre' and 'exit' (thesis form) or 'transform'");
}

TEST_F(SceneErrors, StretchedIntensityMustBeBelowOne) {
    std::string error = load_error(R"(, "regions": [{"kind": "warped", "mesh": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}},
        "axis": [0, 0, 1], "mode": "stretched", "intensity": 1}])");
    EXPECT_CONTAINS(error, "at /regions/0/intensity: expected a stretched intensity below 1");
}

TEST_F(SceneErrors, TwoWayPortalAddsItsInverseTwin) {
    auto path = write("scene.json", R"({"format": "bolyai-scene/1", "name": "t", "materials": {"grey": {}},
        "objects": )" + std::string(kFloor) + R"(, "portals": [{"mesh": {"quad": {"min": [0, 0, 0], "max": [1, 1, 0]}},
        "transform": {"scale": 2, "rotation": {"axis": [0, 1, 0], "angle_deg": 90}, "translation": [10, 0, 0]}, "two_way": true}]})");
    auto scene = load_scene(path);
    ASSERT_TRUE(scene.ok()) << scene.error();
    ASSERT_EQ(scene->portals.size(), 2u);
    const Portal &a = scene->portals[0], &b = scene->portals[1];
    EXPECT_EQ(a.twin, 1);
    EXPECT_EQ(b.twin, 0);
    glm::dvec3 p(0.3, 0.7, 0), back = b.transform.apply_point(a.transform.apply_point(p));
    EXPECT_NEAR(glm::length(back - p), 0, 1e-12);
    // The twin surface is the image of the first.
    EXPECT_NEAR(glm::length(glm::dvec3(b.mesh.positions[2]) - a.transform.apply_point(glm::dvec3(a.mesh.positions[2]))), 0, 1e-4);
}

}  // namespace
}  // namespace bolyai
