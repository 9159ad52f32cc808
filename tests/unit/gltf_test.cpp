// glTF 2.0 imports (scene/gltf.h, the scene format's "imports"): meshes in world space through
// their node transforms, normals, base-colour factors and textures, and portals and regions
// given by nodes' custom properties (extras); the example file and the script that makes it.
#include "scene/gltf.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scene/load.h"
#include "scene/mesh.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path source_dir = BOLYAI_SOURCE_DIR;
const fs::path example_scene = source_dir / "scenes/showcase/gltf-portal-room.json";
const fs::path example_file = source_dir / "scenes/showcase/gltf/portal-room.glb";

std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t chunk = 0;
        for (std::size_t k = 0; k < 3; ++k) chunk = chunk << 8 | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? digits[chunk >> (18 - 6 * k) & 63] : '=';
    }
    return out;
}

const SceneObject* object_named(const Scene& scene, const std::string& name) {
    for (const SceneObject& object : scene.objects)
        if (object.name == name) return &object;
    return nullptr;
}

TEST(Gltf, TheExampleSceneLoadsItsMeshesMaterialsAndElements) {
    auto scene = load_scene(example_scene);
    ASSERT_TRUE(scene) << scene.error();
    // The scene file's room walls and roof (five), then the glTF's floor, three wall pieces,
    // pillar, terrace, sphere; the doorway and the box are elements.
    EXPECT_EQ(scene->objects.size(), 12u);
    ASSERT_EQ(scene->portals.size(), 2u);  // two-way: the doorway and its return
    const Portal& door = scene->portals[0];
    EXPECT_EQ(door.name, "Doorway");
    EXPECT_EQ(door.transform.translation, glm::dvec3(5000, 0, -800));  // "transform.translation"
    EXPECT_EQ(door.twin, 1);
    EXPECT_EQ(mesh_bounds(door.mesh).min, glm::vec3(-100, -200, -400));
    EXPECT_EQ(mesh_bounds(door.mesh).max, glm::vec3(100, 100, -400));
    ASSERT_EQ(scene->regions.size(), 1u);
    const Region& squeeze = scene->regions[0];
    EXPECT_EQ(squeeze.name, "Squeeze");
    EXPECT_EQ(squeeze.kind, Region::Kind::Warped);
    EXPECT_TRUE(squeeze.warped.compressed);
    EXPECT_EQ(squeeze.warped.intensity, 2);
    EXPECT_EQ(squeeze.warped.axis, glm::dvec3(0, 0, -1));

    // The pillar is modelled about its origin and placed by its node: 30 degrees about y, then
    // moved to (-450, 0, -900). Its corner (50, -200, 50) lands at R (50, 50) + (-450, -900).
    const SceneObject* pillar = object_named(*scene, "Pillar");
    ASSERT_NE(pillar, nullptr);
    const double c = std::cos(glm::radians(30.0)), s = std::sin(glm::radians(30.0));
    const glm::vec3 corner(float(-450 + c * 50 + s * 50), -200, float(-900 - s * 50 + c * 50));
    float nearest = 1e9f;
    for (const glm::vec3& p : pillar->mesh.positions) nearest = std::min(nearest, glm::length(p - corner));
    EXPECT_LT(nearest, 1e-3f);
    // A box is flat-shaded: its normals, the faces' own, are not kept.
    EXPECT_TRUE(pillar->mesh.normals.empty());

    // The sphere keeps its file's normals (radial), its poles' zero-area triangles dropped, with
    // one warning.
    const SceneObject* sphere = object_named(*scene, "Sphere");
    ASSERT_NE(sphere, nullptr);
    ASSERT_EQ(sphere->mesh.normals.size(), sphere->mesh.positions.size());
    for (std::size_t v = 0; v < sphere->mesh.positions.size(); ++v)
        EXPECT_GT(glm::dot(sphere->mesh.normals[v], glm::normalize(sphere->mesh.positions[v] - glm::vec3(5000, -80, -1600))),
                  0.9999f);
    EXPECT_EQ(sphere->mesh.triangles.size(), 24u * 48 * 2 - 2 * 48);
    ASSERT_EQ(scene->warnings.size(), 1u);
    EXPECT_EQ(scene->warnings[0], example_file.string() + ": dropped 96 degenerate triangles (zero area)");

    // Materials: base colour factors; the floor's checker texture, tinted by its factor.
    const Material& gold = scene->materials[sphere->material];
    EXPECT_EQ(gold.albedo, glm::vec3(0.95f, 0.75f, 0.3f));
    EXPECT_EQ(gold.texture, -1);
    EXPECT_NEAR(gold.ks, 0.35, 1e-6);  // (1 - roughness 0.3) / 2
    const Material& stone = scene->materials[object_named(*scene, "Floor")->material];
    ASSERT_GE(stone.texture, 0);
    const Image8& checker = scene->textures[stone.texture].image;
    EXPECT_EQ(checker.width, 64);
    // The light squares (230) times 0.9 in linear light, back in sRGB: 220.
    EXPECT_NEAR(checker.at(0, 0)[0], 220, 1);
    EXPECT_EQ(object_named(*scene, "Floor")->mesh.uvs.size(), 4u);
}

TEST(Gltf, TheExampleFileIsWhatItsScriptMakes) {
    const fs::path out = fs::temp_directory_path() / ("bolyai-gltf-" + std::to_string(std::random_device{}()) + ".glb");
    const std::string command = "node " + (source_dir / "scripts/make-gltf-example.mjs").string() + " " + out.string() + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    EXPECT_EQ(read_bytes(out), read_bytes(example_file)) << "run scripts/make-gltf-example.mjs to update the example";
    fs::remove(out);
}

TEST(Gltf, TintingAppliesTheFactorInLinearLight) {
    Image8 grey(1, 1, 3);
    grey.pixels = {128, 128, 128};
    const Image8 tinted = tinted_image(grey, glm::vec3(1, 0.5f, 0));
    EXPECT_EQ(tinted.pixels[0], 128);
    EXPECT_NEAR(tinted.pixels[1], 92, 1);  // sRGB of half of 128's linear value: 0.3623 * 255
    EXPECT_EQ(tinted.pixels[2], 0);
}

// ---- element custom properties are checked as the scene format's fields ---------------------

// A copy of the example's glTF with one node's extras replaced, and a scene importing it.
class EditedExample : public ::testing::Test {
protected:
    void SetUp() override {
        folder_ = fs::temp_directory_path() / ("bolyai-gltf-" + std::to_string(std::random_device{}()));
        fs::create_directories(folder_);
    }
    void TearDown() override { fs::remove_all(folder_); }

    // Writes the example as a .gltf (JSON with its buffer as a data URI), the node named node
    // given extras; returns the loaded scene.
    Expected<Scene> load_with(const std::string& node, const json& extras) {
        const std::string glb = read_bytes(example_file);
        const std::uint32_t json_length = *reinterpret_cast<const std::uint32_t*>(glb.data() + 12);
        json document = json::parse(glb.substr(20, json_length));
        const std::string bin = glb.substr(20 + json_length + 8);
        for (json& entry : document["nodes"])
            if (entry["name"] == node) entry["extras"] = extras;
        document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
        std::ofstream(folder_ / "room.gltf") << document.dump();
        std::ofstream(folder_ / "scene.json") << R"({"format": "bolyai-scene/1", "name": "edited", "imports": [{"gltf": "room.gltf"}]})";
        return load_scene(folder_ / "scene.json");
    }
    std::string where(const std::string& node, int index) const {
        return (folder_ / "room.gltf").string() + " (node '" + node + "'): at /nodes/" + std::to_string(index) + "/extras";
    }

    fs::path folder_;
};

TEST_F(EditedExample, AsGltfWithItsBufferInline) {
    auto scene = load_with("Pillar", json::object());
    ASSERT_TRUE(scene) << scene.error();
    EXPECT_EQ(scene->objects.size(), 7u);
    EXPECT_EQ(scene->portals.size(), 2u);
}

TEST_F(EditedExample, AUnknownFieldIsNamedWithItsNode) {
    auto scene = load_with("Doorway", {{"bolyai", "portal"}, {"exit", {0, 0, 0}}, {"centre", {0, 0, 0}}, {"size", 3}});
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.error(), where("Doorway", 7) + ": unknown field 'size'; expected one of: bolyai, name, centre, exit, transform, two_way");
}

TEST_F(EditedExample, AWrongKindOrValueIsNamed) {
    auto door = load_with("Doorway", {{"bolyai", "door"}});
    ASSERT_FALSE(door);
    EXPECT_EQ(door.error(), where("Doorway", 7) + "/bolyai: expected one of 'portal', 'region', got 'door'");
    auto stretched = load_with("Squeeze", {{"bolyai", "region"}, {"kind", "warped"}, {"axis", {0, 0, -1}},
                                           {"mode", "stretched"}, {"intensity", 1}});
    ASSERT_FALSE(stretched);
    EXPECT_EQ(stretched.error(),
              where("Squeeze", 8) + "/intensity: expected a stretched intensity below 1 (1 would be an endless tunnel)");
    auto axis = load_with("Squeeze", {{"bolyai", "region"}, {"kind", "warped"}, {"transform.axis", 1}});
    ASSERT_FALSE(axis);
    EXPECT_NE(axis.error().find(where("Squeeze", 8) + ": unknown field 'transform'"), std::string::npos) << axis.error();
}

TEST_F(EditedExample, DottedNamesNestLikeTheSceneFormat) {
    auto scene = load_with("Doorway", {{"bolyai", "portal"}, {"transform.rotation.axis", {0, 1, 0}},
                                       {"transform.rotation.angle_deg", 90}, {"transform.translation", {10, 0, 0}}});
    ASSERT_TRUE(scene) << scene.error();
    ASSERT_EQ(scene->portals.size(), 1u);
    const glm::dvec3 turned = scene->portals[0].transform.apply_vector({0, 0, -1});
    EXPECT_NEAR(turned.x, -1, 1e-12);
    EXPECT_NEAR(turned.z, 0, 1e-12);
    EXPECT_EQ(scene->portals[0].transform.translation, glm::dvec3(10, 0, 0));
}

TEST_F(EditedExample, ARegionMustBeClosed) {
    // The doorway is a single quad: as a region it is no closed surface.
    auto scene = load_with("Doorway", {{"bolyai", "region"}, {"kind", "scaling"}, {"axis", {0, 0, -1}},
                                       {"final_size", 0.5}, {"length", 100}, {"ceiling", 200}});
    ASSERT_FALSE(scene);
    EXPECT_NE(scene.error().find(where("Doorway", 7) + " (its mesh): the region's mesh is not closed"), std::string::npos)
        << scene.error();
}

}  // namespace
}  // namespace bolyai
