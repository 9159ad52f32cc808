// Scenes far from the origin and at other scales render like the originals: every scene of
// tests/references/views.json is rewritten with its coordinates scaled by 1e-3 or 1e4, or moved
// 1e6 units along each axis, and each view (its pose transformed alike) must match the original
// scene's render: no acne, no light leaks, no holes where the scene's numbers got large.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "image/compare.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "views.h"

namespace bolyai {
namespace {

using nlohmann::json;

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;

// x -> s x + t applied to a whole scene file.
struct Change {
    const char* name;
    double s;
    glm::dvec3 t;

    glm::dvec3 point(const glm::dvec3& p) const { return s * p + t; }
};

json to_json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }
glm::dvec3 from_json(const json& v) { return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; }

void change_mesh(json& mesh, const Change& c) {
    if (mesh.contains("uv_scale")) mesh["uv_scale"] = mesh["uv_scale"].get<double>() * c.s;
    if (mesh.contains("transform")) {
        // s (k R x + u) + t = (s k) R x + (s u + t)
        json& m = mesh["transform"];
        m["scale"] = m.value("scale", 1.0) * c.s;
        glm::dvec3 u = m.contains("translation") ? from_json(m["translation"]) : glm::dvec3(0);
        m["translation"] = to_json(c.point(u));
        return;
    }
    if (mesh.contains("obj")) {
        mesh["transform"] = {{"scale", c.s}, {"translation", to_json(c.t)}};
        return;
    }
    for (const char* shape : {"box", "quad"})
        if (mesh.contains(shape))
            for (const char* corner : {"min", "max"}) mesh[shape][corner] = to_json(c.point(from_json(mesh[shape][corner])));
}

// The changed scene is written elsewhere: the files it names (meshes, textures) by their whole
// path, from the folder of the scene it was made from.
void name_files_from(json& node, const std::filesystem::path& folder) {
    if (node.is_object()) {
        for (auto& [key, value] : node.items()) {
            if ((key == "obj" || key == "file") && value.is_string()) value = (folder / value.get<std::string>()).string();
            else name_files_from(value, folder);
        }
    } else if (node.is_array()) {
        for (auto& element : node) name_files_from(element, folder);
    }
}

json change_scene(json scene, const Change& c, const std::filesystem::path& folder) {
    name_files_from(scene, folder);
    scene["floor_y"] = scene.value("floor_y", -200.0) * c.s + c.t.y;
    for (const char* length : {"eye_height", "body_radius", "walk_speed"})
        if (scene.contains(length)) scene[length] = scene[length].get<double>() * c.s;
    if (scene.contains("start") && scene["start"].contains("position"))
        scene["start"]["position"] = to_json(c.point(from_json(scene["start"]["position"])));
    for (auto& object : scene["objects"]) change_mesh(object["mesh"], c);
    if (scene.contains("lights"))
        for (auto& light : scene["lights"])
            if (light["type"] == "point") {
                light["position"] = to_json(c.point(from_json(light["position"])));
                light["intensity"] = light["intensity"].get<double>() * c.s * c.s;  // irradiance falls as 1/r^2
            }
    if (scene.contains("portals"))
        for (auto& portal : scene["portals"]) {
            change_mesh(portal["mesh"], c);
            if (portal.contains("centre")) {
                portal["centre"] = to_json(c.point(from_json(portal["centre"])));
                portal["exit"] = to_json(c.point(from_json(portal["exit"])));
            } else {
                // Conjugated: x -> s(k R (x - t)/s + u) + t = k R x + (s u + t - k R t).
                json& m = portal["transform"];
                double k = m.value("scale", 1.0);
                glm::dquat r(1, 0, 0, 0);
                if (m.contains("rotation"))
                    r = glm::angleAxis(glm::radians(m["rotation"]["angle_deg"].get<double>()),
                                       glm::normalize(from_json(m["rotation"]["axis"])));
                glm::dvec3 u = m.contains("translation") ? from_json(m["translation"]) : glm::dvec3(0);
                m["translation"] = to_json(c.s * u + c.t - k * (r * c.t));
            }
        }
    if (scene.contains("regions"))
        for (auto& region : scene["regions"]) {
            change_mesh(region["mesh"], c);
            if (region.contains("length")) region["length"] = region["length"].get<double>() * c.s;
            if (region.contains("ceiling")) region["ceiling"] = region["ceiling"].get<double>() * c.s + c.t.y;
        }
    return scene;
}

// Original, changed and their difference (times 8) side by side, for people to look at.
Image8 side_by_side(const Image8& a, const Image8& b) {
    Image8 out(3 * a.width, a.height, 3);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                std::uint8_t pa = a.pixels[(std::size_t(y) * a.width + x) * a.channels + c];
                std::uint8_t pb = b.pixels[(std::size_t(y) * b.width + x) * b.channels + c];
                out.at(x, y)[c] = pa;
                out.at(a.width + x, y)[c] = pb;
                out.at(2 * a.width + x, y)[c] = std::uint8_t(std::min(255, 8 * std::abs(int(pa) - int(pb))));
            }
    return out;
}

// The bounds every changed view must meet against the original's render. What differs is single
// pixels along silhouettes and shadow edges, whose rays pass within float rounding of an edge and
// fall the other way once the numbers change (build/test-artifacts/precision/ shows each view
// beside its original and their difference). Measured worst (2026-12-12): 34.5 dB and 0.45% (the
// shrinking tunnel scaled by 1e4 from inside, whose two wall edges stand exactly on pixel
// columns). Without the anchor, the scene moved 1e6 away dropped to 30.3 dB with 2.9% bad
// pixels: whole shadow bands moved.
constexpr double kMinPsnrDb = 33;
constexpr double kMaxBadFraction = 0.006;

// A scene and its renderer, loaded once.
struct Loaded {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Renderer> renderer;
};

Loaded load(const std::filesystem::path& path) {
    auto scene = load_scene(path);
    EXPECT_TRUE(scene.ok()) << scene.error();
    if (!scene) return {};
    Loaded loaded{std::make_unique<Scene>(std::move(scene.value())), nullptr};
    loaded.renderer = std::make_unique<Renderer>(*loaded.scene);
    return loaded;
}

// The originals, shared by the three changes.
const Loaded& original(const std::filesystem::path& path) {
    static std::map<std::filesystem::path, Loaded> originals;
    auto found = originals.find(path);
    if (found == originals.end()) found = originals.emplace(path, load(path)).first;
    return found->second;
}

class ScenePrecision : public ::testing::TestWithParam<Change> {};

TEST_P(ScenePrecision, ChangedScenesRenderLikeTheOriginals) {
    const Change& change = GetParam();
    json spec = json::parse(std::ifstream(kSource / "tests/references/views.json"));
    const int width = spec["size"][0], height = spec["size"][1];
    auto dir = std::filesystem::current_path() / "build/test-artifacts/precision";
    std::filesystem::create_directories(dir);
    double worst_psnr = INFINITY, worst_bad = 0;
    // Views of one scene follow each other in the file: each changed scene is loaded once.
    Loaded changed;
    std::filesystem::path loaded_path;
    for (const json& view : spec["views"]) {
        std::filesystem::path scene_path = kSource / view["scene"].get<std::string>();
        std::string name = scene_path.stem().string() + "-" + view["view"].get<std::string>();
        SCOPED_TRACE(name);
        if (scene_path != loaded_path) {
            std::filesystem::path changed_path = dir / (scene_path.stem().string() + "-" + change.name + ".json");
            std::ofstream(changed_path) << change_scene(json::parse(std::ifstream(scene_path)), change, scene_path.parent_path()).dump(1);
            changed = load(changed_path);
            ASSERT_TRUE(changed.scene);
            loaded_path = scene_path;
        }
        const Loaded& first = original(scene_path);
        ASSERT_TRUE(first.scene);
        Image8 a = render_view(*first.scene, *first.renderer, view, width, height);
        Image8 b = render_view(*changed.scene, *changed.renderer, view, width, height, change.s, change.t);
        ASSERT_TRUE(write_image(dir / (name + "-" + change.name + ".png"), side_by_side(a, b)).ok());
        auto difference = compare_images(b, a);
        ASSERT_TRUE(difference.ok()) << difference.error();
        std::printf("[ precision ] %-40s %-8s PSNR %6.2f dB, bad pixels %.4f\n", name.c_str(), change.name,
                    difference->psnr_db, difference->bad_pixel_fraction);
        worst_psnr = std::min(worst_psnr, difference->psnr_db);
        worst_bad = std::max(worst_bad, difference->bad_pixel_fraction);
        EXPECT_GE(difference->psnr_db, kMinPsnrDb);
        EXPECT_LE(difference->bad_pixel_fraction, kMaxBadFraction);
    }
    std::printf("[ precision ] %s: worst PSNR %.2f dB, worst bad-pixel fraction %.4f\n", change.name, worst_psnr,
                worst_bad);
}

// The anchor is the start rounded to whole multiples of 2048: zero for the scenes here, and
// scene positions plus the anchor are the file's numbers.
TEST(ScenePrecisionAnchor, NearTheStartAndExact) {
    auto near = load_scene(kSource / "scenes/showcase/door-onto-ceiling.json");
    ASSERT_TRUE(near.ok()) << near.error();
    EXPECT_EQ(near->anchor, glm::dvec3(0));
    for (const char* tunnel : {"scenes/thesis/4-compressed-tunnel.json", "scenes/thesis/8-rotating-tunnel-2.json"}) {
        auto scene = load_scene(kSource / tunnel);
        ASSERT_TRUE(scene.ok()) << scene.error();
        EXPECT_EQ(scene->anchor, glm::dvec3(0)) << tunnel << " starts 650-750 units out: the file's coordinates";
    }
    EXPECT_EQ(near->start.position, glm::dvec3(0, 0, 300));

    auto dir = std::filesystem::current_path() / "build/test-artifacts/precision";
    std::filesystem::create_directories(dir);
    Change far{"far", 1, glm::dvec3(1e6, -3e6, 2.5e6)};
    std::filesystem::path path = dir / "door-onto-ceiling-anchor.json";
    std::ofstream(path) << change_scene(json::parse(std::ifstream(kSource / "scenes/showcase/door-onto-ceiling.json")), far, kSource / "scenes/showcase");
    auto moved = load_scene(path);
    ASSERT_TRUE(moved.ok()) << moved.error();
    EXPECT_EQ(moved->anchor, glm::dvec3(999424, -3000320, 2500608));  // the nearest multiples of 2048
    EXPECT_EQ(moved->start.position + moved->anchor, far.point({0, 0, 300}));
    EXPECT_EQ(moved->floor_y + moved->anchor.y, near->floor_y + far.t.y);
    // The door (a two-way portal) maps the same points, in scene coordinates, up to a few
    // double ULPs of 3e6 (5e-10 each).
    glm::dvec3 p(10, -50, -510);
    EXPECT_LT(glm::length(moved->portals[0].transform.apply_point(far.point(p) - moved->anchor) + moved->anchor -
                          far.point(near->portals[0].transform.apply_point(p))),
              1e-8);
    ASSERT_EQ(moved->objects.size(), near->objects.size());
    for (std::size_t o = 0; o < near->objects.size(); ++o)
        for (std::size_t v = 0; v < near->objects[o].mesh.positions.size(); ++v)
            ASSERT_EQ(glm::dvec3(moved->objects[o].mesh.positions[v]) + moved->anchor,
                      far.point(glm::dvec3(near->objects[o].mesh.positions[v])))
                << "object " << o << " vertex " << v;
}

INSTANTIATE_TEST_SUITE_P(Changes, ScenePrecision,
                         ::testing::Values(Change{"milli", 1e-3, glm::dvec3(0)}, Change{"x10000", 1e4, glm::dvec3(0)},
                                           Change{"far", 1, glm::dvec3(1e6)}),
                         [](const ::testing::TestParamInfo<Change>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace bolyai
