// bolyai import-thesis: the thesis' OBJ/MTL dialect, the composition table, and the import of
// the thesis' own resources folder (../shared/thesis-resources) as it ships: what it holds is
// read, what is broken is named with its file and line, and the result agrees with SPEC 5 and
// with the authored look-alikes (scenes/thesis). How the imported scenes render against the
// thesis' own renders: thesis_renders_test.cpp.
#include "scene/thesis_import.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "stream/scene_catalog.h"
#include "scene/load.h"
#include "scene/mesh.h"
#include "shared_files.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path source_dir = BOLYAI_SOURCE_DIR;
const fs::path authored_dir = source_dir / "scenes/thesis";

const char* const scene_files[] = {"1-3d-portal.json",       "2-simple-portal.json",    "3-infinite-tunnel.json",
                                   "4-compressed-tunnel.json", "5-expanded-tunnel.json", "6-shrinking-tunnel.json",
                                   "7-rotating-tunnel.json", "8-rotating-tunnel-2.json"};
const char* const imported_files[] = {
    "thesis-1-3d-portal.json",         "thesis-2-simple-portal.json",   "thesis-3-infinite-tunnel.json",
    "thesis-4-compressed-tunnel.json", "thesis-5-expanded-tunnel.json", "thesis-6-shrinking-tunnel.json",
    "thesis-7-rotating-tunnel.json",   "thesis-8-rotating-tunnel-2.json"};

json without(json entry, const std::vector<std::string>& keys) {
    for (const std::string& key : keys) entry.erase(key);
    return entry;
}

class TemporaryFolder {
public:
    TemporaryFolder() : path_(fs::temp_directory_path() / ("bolyai-thesis-" + std::to_string(std::random_device{}()))) {
        fs::create_directories(path_);
    }
    ~TemporaryFolder() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

json read_json(const fs::path& path) {
    std::ifstream in(path);
    return json::parse(in);
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

Expected<ThesisObj> parse_obj(const std::string& text, ThesisRole role, const std::string& name = "test.obj") {
    std::istringstream in(text);
    return parse_thesis_obj(in, name, role);
}

Expected<ThesisMaterial> parse_mtl(const std::string& text) {
    std::istringstream in(text);
    return parse_thesis_mtl(in, "test.mtl");
}

const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// The thesis' resources folder as its program ships it (../shared/thesis-resources), imported
// once for the tests that only read the result.
class ImportedThesis : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_NO_FATAL_FAILURE(require_shared("thesis-resources", resources_));
        if (!out_) {
            out_ = new TemporaryFolder;
            auto written = import_thesis(resources_, out_->path());
            ASSERT_TRUE(written) << written.error();
            written_ = new std::vector<fs::path>(written.value());
        }
    }
    static json scene(int number) { return read_json(out_->path() / imported_files[number - 1]); }
    static Scene loaded(int number) {
        auto scene = load_scene(out_->path() / imported_files[number - 1]);
        EXPECT_TRUE(scene) << scene.error();
        return scene ? std::move(scene.value()) : Scene{};
    }

    fs::path resources_;
    static TemporaryFolder* out_;
    static std::vector<fs::path>* written_;
};
TemporaryFolder* ImportedThesis::out_ = nullptr;
std::vector<fs::path>* ImportedThesis::written_ = nullptr;

TEST_F(ImportedThesis, WritesEightScenesThatLoad) {
    ASSERT_EQ(written_->size(), 8u);
    // objects, portals, regions, textures: MANIFEST.md's table
    const std::size_t parts[8][4] = {{2, 1, 0, 2}, {5, 1, 0, 2}, {1, 2, 0, 1}, {5, 0, 1, 2},
                                     {5, 0, 1, 2}, {5, 0, 1, 2}, {5, 0, 1, 2}, {5, 0, 2, 2}};
    for (int number = 1; number <= 8; ++number) {
        SCOPED_TRACE(imported_files[number - 1]);
        EXPECT_EQ((*written_)[number - 1], out_->path() / imported_files[number - 1]);
        Scene scene = loaded(number);
        EXPECT_TRUE(scene.warnings.empty()) << (scene.warnings.empty() ? "" : scene.warnings.front());
        EXPECT_EQ(scene.objects.size(), parts[number - 1][0]);
        EXPECT_EQ(scene.portals.size(), parts[number - 1][1]);
        EXPECT_EQ(scene.regions.size(), parts[number - 1][2]);
        EXPECT_EQ(scene.textures.size(), parts[number - 1][3]);
        EXPECT_EQ(scene.sky.kind, SkyKind::CubeCross);
        EXPECT_EQ(scene.sky.cube_cross.width, 2048);
    }
}

TEST_F(ImportedThesis, CleanObjKeepsOnlyGeometryAndComments) {
    std::istringstream obj(read_text(out_->path() / "thesis-files/shrinkTunnel.obj"));
    int faces = 0;
    for (std::string line; std::getline(obj, line);) {
        std::string keyword = line.substr(0, line.find(' '));
        EXPECT_TRUE(keyword == "#" || keyword == "v" || keyword == "vt" || keyword == "f") << line;
        faces += keyword == "f";
    }
    EXPECT_EQ(faces, 12);
}

// SPEC section 5's numbers, as the thesis' files state them.
TEST_F(ImportedThesis, ElementsAreTheThesisOwn) {
    json portal = scene(1)["portals"][0];
    EXPECT_EQ(portal["centre"], json({-150, 0, 150}));
    EXPECT_EQ(portal["exit"], json({-150, 0, -400}));
    // portal1.obj writes "e 10000.0 25.0 0.0 1.0": a point with w = 1, kept as the thesis has it.
    EXPECT_EQ(scene(2)["portals"][0]["exit"], json({10000, 25, 0}));
    EXPECT_EQ(scene(2)["floor_y"], -100);
    EXPECT_EQ(scene(2)["eye_height"], 100);
    json tunnel = scene(3)["portals"];
    EXPECT_EQ(tunnel[0]["centre"], json({0, 0, -1150}));
    EXPECT_EQ(tunnel[0]["exit"], json({0, 0, 330}));
    EXPECT_EQ(tunnel[1]["exit"], json({0, 0, -1130}));

    json compressed = scene(4)["regions"][0], stretched = scene(5)["regions"][0];
    EXPECT_EQ(compressed["mode"], "compressed");
    EXPECT_EQ(compressed["intensity"], 3);
    EXPECT_EQ(compressed["axis"], json({0, 0, -1}));
    EXPECT_EQ(stretched["mode"], "stretched");
    EXPECT_DOUBLE_EQ(stretched["intensity"].get<double>(), 0.8);
    json scaling = scene(6)["regions"][0];
    EXPECT_EQ(scaling["kind"], "scaling");
    EXPECT_DOUBLE_EQ(scaling["final_size"].get<double>(), 0.3);
    EXPECT_EQ(scaling["length"], 390);
    EXPECT_EQ(scaling["ceiling"], 205);
    json rolling = scene(7)["regions"][0];
    EXPECT_EQ(rolling["angle_deg"], 180);
    EXPECT_EQ(rolling["body_axis"], json({0, 0, 1}));
    EXPECT_EQ(rolling["length"], 590);
    json yawing = scene(8)["regions"];
    ASSERT_EQ(yawing.size(), 2u);
    EXPECT_EQ(yawing[0]["axis"], json({0, 0, -1}));
    EXPECT_EQ(yawing[1]["axis"], json({-1, 0, 0}));
    for (const json& region : yawing) EXPECT_EQ(region["body_axis"], json({0, 1, 0}));

    // The region boxes of SPEC 5: x, y and z ranges.
    const float boxes[5][6] = {{495, 805, -205, 105, -595, -5}, {495, 805, -205, 105, -595, -5},
                               {495, 805, -205, 205, -395, -5}, {495, 805, -205, 105, -595, -5},
                               {495, 1005, -205, 105, -595, -5}};
    for (int number = 4; number <= 8; ++number) {
        const Scene loaded_scene = loaded(number);
        for (const Region& region : loaded_scene.regions) {
            const Bounds bounds = mesh_bounds(region.mesh);
            const float* box = boxes[number - 4];
            EXPECT_EQ(bounds.min, glm::vec3(box[0], box[2], box[4])) << number;
            EXPECT_EQ(bounds.max, glm::vec3(box[1], box[3], box[5])) << number;
        }
    }
}

TEST_F(ImportedThesis, MaterialsAndLightsAreConverted) {
    json materials = scene(1)["materials"];
    // phongMaterial.mtl: "ka 0.1 0.1 0.1", "kd 0.6 0.6 0.6", "ks 0.3 0.3 0.3", "ns 20.0".
    EXPECT_EQ(materials["testingCube"], json({{"texture", "wall"}, {"ka", 0.1}, {"kd", 0.6}, {"ks", 0.3}, {"ns", 20}}));
    // diffuseMaterial.mtl: ka 0.4, kd 1, ks 0, ns 0.
    EXPECT_EQ(materials["floor"], json({{"texture", "tilesFloor"}, {"ka", 0.4}, {"kd", 1}, {"ks", 0}, {"ns", 0}}));
    json lights = scene(1)["lights"];
    ASSERT_EQ(lights.size(), 3u);
    EXPECT_EQ(lights[0]["position"], json({100, 100, -150}));
    EXPECT_NEAR(lights[0]["intensity"].get<double>(), 549019.6078, 1e-3);  // 7000 * 2e4 / 255
    EXPECT_EQ(lights[1]["direction"], json({-1, -1, -1}));
    EXPECT_NEAR(lights[1]["intensity"].get<double>(), 0.31373, 1e-5);  // 80 / 255
}

TEST_F(ImportedThesis, TexturesAndSkyAreTheThesisOwnFiles) {
    for (int number = 1; number <= 8; ++number) {
        json imported = scene(number);
        std::vector<std::string> files = {imported["sky"]["cube_cross"].get<std::string>()};
        for (const auto& texture : imported["textures"]) files.push_back(texture["file"].get<std::string>());
        for (const std::string& file : files)
            EXPECT_EQ(read_text(out_->path() / file), read_text(resources_ / fs::path(file).filename())) << file;
    }
}

// The thesis looks a texture coordinate v up as a fraction of the image's height from its top
// row, as our texture lookups do; OBJ readers count from the bottom. Every vertex of every
// object, as loaded, must sample the texel the thesis samples: (u, v) as its file says.
TEST_F(ImportedThesis, TextureRowsCountFromTheTopAsTheThesisReadsThem) {
    for (int number = 1; number <= 8; ++number) {
        const Scene loaded_scene = loaded(number);
        for (const SceneObject& object : loaded_scene.objects) {
            SCOPED_TRACE(object.name);
            auto original = read_thesis_obj(resources_ / (object.name + ".obj"), ThesisRole::Object);
            ASSERT_TRUE(original) << original.error();
            // Position -> the (u, v) its corners have in the file; v went through 1 - v twice
            // on the way (clean copy, reader), so it is compared to within float rounding.
            std::multimap<std::array<float, 3>, std::array<double, 2>> in_file;
            for (const auto& face : original->geometry.faces)
                for (const ThesisCorner& corner : face) {
                    const ThesisVec3& p = original->geometry.positions[corner.position];
                    in_file.emplace(std::array<float, 3>{float(p[0]), float(p[1]), float(p[2])},
                                    original->geometry.texcoords[corner.texcoord]);
                }
            ASSERT_FALSE(object.mesh.positions.empty());
            for (std::size_t v = 0; v < object.mesh.positions.size(); ++v) {
                const glm::vec3 p = object.mesh.positions[v];
                const glm::vec2 uv = object.mesh.uvs[v];
                auto [first, last] = in_file.equal_range({p.x, p.y, p.z});
                const bool found = std::any_of(first, last, [&](const auto& entry) {
                    return std::abs(uv.x - entry.second[0]) < 1e-6 && std::abs(uv.y - entry.second[1]) < 1e-6;
                });
                EXPECT_TRUE(found) << "vertex (" << p.x << ", " << p.y << ", " << p.z << ") samples (" << uv.x << ", " << uv.y
                                   << "), which no corner there names";
            }
        }
    }
}

// The element parameters, lights and levels of the authored look-alikes (scenes/thesis) are
// those of the thesis' files, but for scene 2's exit, the deliberate fix of SPEC 5.
TEST_F(ImportedThesis, AgreesWithTheAuthoredScenes) {
    for (int number = 1; number <= 8; ++number) {
        SCOPED_TRACE(imported_files[number - 1]);
        json authored = read_json(authored_dir / scene_files[number - 1]);
        json imported = scene(number);
        EXPECT_EQ(imported["floor_y"], authored.value("floor_y", -200.0));
        EXPECT_EQ(imported["eye_height"], authored.value("eye_height", 200.0));
        EXPECT_EQ(imported["lights"], authored["lights"]);
        for (const char* list : {"portals", "regions"}) {
            json authored_list = authored.value(list, json::array());
            ASSERT_EQ(imported[list].size(), authored_list.size());
            for (std::size_t i = 0; i < authored_list.size(); ++i) {
                std::vector<std::string> differing = {"mesh", "name"};
                if (number == 2) differing.push_back("exit");
                EXPECT_EQ(without(imported[list][i], differing), without(authored_list[i], differing));
            }
        }
    }
}

// make thesis imports into scenes/imported/: the server's catalog, which scans its folder of
// scenes recursively, then offers the eight beside the authored ones, whose ids they do not take
// and whose keys 1-8 they leave alone.
TEST_F(ImportedThesis, TheServerMenuOffersThemBesideTheAuthoredScenes) {
    TemporaryFolder scenes;
    fs::copy(source_dir / "scenes", scenes.path(), fs::copy_options::recursive);
    auto authored = SceneCatalog::scan(scenes.path());
    ASSERT_TRUE(authored) << authored.error();
    ASSERT_TRUE(import_thesis(resources_, scenes.path() / "imported").ok());
    auto catalog = SceneCatalog::scan(scenes.path());
    ASSERT_TRUE(catalog) << catalog.error();
    EXPECT_EQ(catalog->entries().size(), authored->entries().size() + 8);
    for (int number = 1; number <= 8; ++number) {
        const CatalogEntry* entry = catalog->find(fs::path(imported_files[number - 1]).stem().string());
        ASSERT_NE(entry, nullptr) << imported_files[number - 1];
        EXPECT_EQ(entry->key, 0);
        EXPECT_EQ(entry->name, thesis_scenes()[number - 1].name);
        EXPECT_FALSE(entry->hint.empty());  // the page's start card says what to try
        auto loaded = catalog->load(entry->id);
        EXPECT_TRUE(loaded) << loaded.error();
    }
}

// ---- what is broken in a copy of the folder -------------------------------------------------

class ThesisFolderCopy : public ::testing::Test {
protected:
    void SetUp() override {
        fs::path resources;
        ASSERT_NO_FATAL_FAILURE(require_shared("thesis-resources", resources));
        fs::copy(resources, work_.path() / "resources");
        // The shared folder may be read-only; its copy must be writable to be broken.
        for (const auto& file : fs::directory_iterator(work_.path() / "resources"))
            fs::permissions(file.path(), fs::perms::owner_write, fs::perm_options::add);
    }
    fs::path resource(const std::string& name) const { return work_.path() / "resources" / name; }
    // Replaces the first occurrence of from in the file; returns the line it is on.
    int replace_in(const std::string& name, const std::string& from, const std::string& to) {
        std::string text = read_text(resource(name));
        std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        std::ofstream(resource(name), std::ios::binary) << text;
        return 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
    }
    Expected<std::vector<fs::path>> import() { return import_thesis(work_.path() / "resources", work_.path() / "scenes"); }

    TemporaryFolder work_;
};

TEST_F(ThesisFolderCopy, BadNumberNamesFileAndLine) {
    int line = replace_in("shrinkTunnel.obj", "l 390", "l long");
    auto written = import();
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(),
              resource("shrinkTunnel.obj").string() + ":" + std::to_string(line) + ": expected 1 number after 'l', got \"long\"");
}

TEST_F(ThesisFolderCopy, ColouredMtlFactorNamesFileAndLine) {
    int line = replace_in("phongMaterial.mtl", "ks 0.3 0.3 0.3", "ks 0.3 0.2 0.3");
    auto written = import();
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(), resource("phongMaterial.mtl").string() + ":" + std::to_string(line) +
                                   ": expected three equal numbers (a grey) after 'ks', got \"0.3 0.2 0.3\"; Bolyai's"
                                   " material factors are single numbers");
}

TEST_F(ThesisFolderCopy, ExitAtInfinityNamesFileAndLine) {
    int line = replace_in("portal1.obj", "e 10000.0 25.0 0.0 1.0", "e 10000.0 25.0 0.0 0.0");
    auto written = import();
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(), resource("portal1.obj").string() + ":" + std::to_string(line) +
                                   ": expected w != 0 as the fourth number after 'e' (the exit is a point)");
}

TEST_F(ThesisFolderCopy, MissingFilesAreNamed) {
    fs::remove(resource("rock.jpg"));
    auto no_texture = import();
    ASSERT_FALSE(no_texture);
    EXPECT_EQ(no_texture.error(), resource("rock.jpg").string() + ": no such file");
    fs::remove(resource("diffuseMaterial.mtl"));
    auto no_material = import();
    ASSERT_FALSE(no_material);
    EXPECT_EQ(no_material.error(), resource("diffuseMaterial.mtl").string() + ": no such file");
}

TEST(ImportThesis, NoFolderIsNamed) {
    TemporaryFolder out;
    fs::path nowhere = out.path() / "no-resources";
    auto written = import_thesis(nowhere, out.path() / "scenes");
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(), nowhere.string() + ": not a folder (expected the thesis' resources folder)");
}

// ---- units ----------------------------------------------------------------------------------

TEST(ThesisLights, ConvertToLinearUnits) {
    EXPECT_DOUBLE_EQ(distant_intensity_from_thesis(255), 1);
    EXPECT_DOUBLE_EQ(distant_intensity_from_thesis(200), 200.0 / 255);
    EXPECT_DOUBLE_EQ(point_intensity_from_thesis(10000), 10000 * 2e4 / 255);
}

TEST(ThesisComposition, NamesEightScenesWithTheirElements) {
    const auto& scenes = thesis_scenes();
    ASSERT_EQ(scenes.size(), 8u);
    auto count = [](const ThesisScene& scene, ThesisRole role) {
        return std::count_if(scene.parts.begin(), scene.parts.end(), [&](const ThesisPart& p) { return p.role == role; });
    };
    EXPECT_EQ(count(scenes[0], ThesisRole::Portal), 1);
    EXPECT_EQ(count(scenes[2], ThesisRole::Portal), 2);
    EXPECT_EQ(count(scenes[3], ThesisRole::Warped), 1);
    EXPECT_EQ(count(scenes[5], ThesisRole::Scaling), 1);
    EXPECT_EQ(count(scenes[7], ThesisRole::Rotating), 2);
    for (const ThesisScene& scene : scenes)
        for (const ThesisPart& part : scene.parts)
            EXPECT_EQ(part.role == ThesisRole::Object, !part.texture.empty() && !part.material.empty())
                << scene.output_file << ": " << part.file;
}

// ---- the OBJ dialect ------------------------------------------------------------------------

TEST(ThesisObj, ReadsFaceFormsAndDropsOtherStatements) {
    auto obj = parse_obj(
        "# comment\r\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1\nv 0 1 0\nvt 0 0\nvt 1\nvn 0 0 1\n"
        "usemtl m\ns off\nf 1/1/1 2/2/1 3/1/1\nf 1//1 3//1 4//1\nf -4 -3 -2 -1\nl 1 2\n",
        ThesisRole::Object);
    ASSERT_TRUE(obj) << obj.error();
    const ThesisGeometry& g = obj->geometry;
    EXPECT_EQ(g.positions.size(), 4u);
    ASSERT_EQ(g.texcoords.size(), 2u);
    EXPECT_EQ(g.texcoords[1][1], 0);  // "vt u" leaves v at 0
    ASSERT_EQ(g.faces.size(), 3u);
    EXPECT_EQ(g.faces[0][1].position, 1);
    EXPECT_EQ(g.faces[0][1].texcoord, 1);
    EXPECT_EQ(g.faces[1][2].texcoord, -1);
    ASSERT_EQ(g.faces[2].size(), 4u);
    EXPECT_EQ(g.faces[2][0].position, 0);
    EXPECT_EQ(g.faces[2][3].position, 3);
    EXPECT_TRUE(std::holds_alternative<std::monostate>(obj->element));
}

TEST(ThesisObj, WritesACleanObj) {
    ThesisGeometry geometry;
    geometry.positions = {{0, 0, 0}, {1.5, 0, 0}, {0, -2, 0.25}};
    geometry.texcoords = {{0, 0}, {1, 0.5}};
    geometry.faces = {{{0, 0}, {1, 1}, {2, -1}}};
    std::ostringstream out;
    write_clean_obj(out, geometry, "cube.obj");
    EXPECT_EQ(out.str(),
              "# cube.obj without the thesis' element lines (bolyai import-thesis)\n"
              "v 0 0 0\nv 1.5 0 0\nv 0 -2 0.25\nvt 0 0\nvt 1 0.5\nf 1/1 2/2 3\n");
}

// As the thesis' files hold them: CRLF, a line of a tab alone, comments, an exit with w.
TEST(ThesisObj, ToleratesWhatTheThesisFilesHold) {
    auto portal = parse_obj("v 0 0 0\r\n\t\r\nv 1 0 0 # the second\r\nv 0 1 0\r\n\r\nf 1 2 3\r\n\r\nc 0.0 -25.0 -400.0\r\n"
                            "e 10000.0 25.0 0.0 1.0\r\n",
                            ThesisRole::Portal);
    ASSERT_TRUE(portal) << portal.error();
    EXPECT_EQ(portal->geometry.positions.size(), 3u);
    EXPECT_EQ(std::get<ThesisPortal>(portal->element).exit, (ThesisVec3{10000, 25, 0}));
    auto homogeneous = parse_obj(triangle + "c 0 0 0\ne 2 4 6 2\n", ThesisRole::Portal);
    ASSERT_TRUE(homogeneous) << homogeneous.error();
    EXPECT_EQ(std::get<ThesisPortal>(homogeneous->element).exit, (ThesisVec3{1, 2, 3}));
}

TEST(ThesisObj, ReadsEachElementKind) {
    auto portal = parse_obj(triangle + "c 1 2 3\ne 4 5 6\n", ThesisRole::Portal);
    ASSERT_TRUE(portal) << portal.error();
    EXPECT_EQ(std::get<ThesisPortal>(portal->element).exit, (ThesisVec3{4, 5, 6}));

    auto warped = parse_obj(triangle + "c 0\nd 1 0 0\ni 0.5\n", ThesisRole::Warped);
    ASSERT_TRUE(warped) << warped.error();
    EXPECT_FALSE(std::get<ThesisWarped>(warped->element).compressed);

    // The same letters mean other things here: c is the ceiling, l the length (not a polyline).
    auto scaling = parse_obj(triangle + "d 0 0 -1\ni 0.3\nl 390\nc 205\n", ThesisRole::Scaling);
    ASSERT_TRUE(scaling) << scaling.error();
    EXPECT_EQ(std::get<ThesisScaling>(scaling->element).ceiling, 205);
    EXPECT_EQ(std::get<ThesisScaling>(scaling->element).length, 390);

    auto rotating = parse_obj(triangle + "d 0 0 -1\ni 90\na 0 1 1\nl 100\n", ThesisRole::Rotating);
    ASSERT_TRUE(rotating) << rotating.error();
    EXPECT_EQ(std::get<ThesisRotating>(rotating->element).body_axis, (ThesisVec3{0, 1, 1}));
}

TEST(ThesisObj, BadNumberNamesFileLineAndExpectation) {
    auto obj = parse_obj(triangle + "c 0 0 0\ne 1 x 2\n", ThesisRole::Portal, "portal.obj");
    ASSERT_FALSE(obj);
    EXPECT_EQ(obj.error(), "portal.obj:6: expected 3 to 4 numbers after 'e', got \"1 x 2\"");

    auto short_line = parse_obj(triangle + "c 1\nd 0 0 -1\ni\n", ThesisRole::Warped, "warped.obj");
    ASSERT_FALSE(short_line);
    EXPECT_EQ(short_line.error(), "warped.obj:7: expected 1 number after 'i', got nothing");

    auto vertex = parse_obj("v 0 0\n", ThesisRole::Object, "floor.obj");
    ASSERT_FALSE(vertex);
    EXPECT_EQ(vertex.error(), "floor.obj:1: expected 3 to 4 numbers after 'v', got \"0 0\"");
}

TEST(ThesisObj, MissingElementLineIsNamed) {
    auto obj = parse_obj(triangle + "c 0 0 0\n", ThesisRole::Portal, "portal.obj");
    ASSERT_FALSE(obj);
    EXPECT_EQ(obj.error(), "portal.obj: missing the 'e' line (portal exit) that a portal file needs");

    auto rotating = parse_obj(triangle + "d 0 0 -1\ni 90\nl 100\n", ThesisRole::Rotating, "rotation.obj");
    ASSERT_FALSE(rotating);
    EXPECT_NE(rotating.error().find("missing the 'a' line"), std::string::npos) << rotating.error();
}

TEST(ThesisObj, RejectsValuesOutsideTheirRange) {
    auto flag = parse_obj(triangle + "c 2\nd 0 0 -1\ni 3\n", ThesisRole::Warped);
    ASSERT_FALSE(flag);
    EXPECT_EQ(flag.error(), "test.obj:5: expected 0 (stretched) or 1 (compressed) after 'c'");

    auto endless = parse_obj(triangle + "c 0\nd 0 0 -1\ni 1\n", ThesisRole::Warped);
    ASSERT_FALSE(endless);
    EXPECT_NE(endless.error().find("test.obj:7:"), std::string::npos) << endless.error();

    auto direction = parse_obj(triangle + "d 0 0 0\ni 0.3\nl 390\nc 205\n", ThesisRole::Scaling);
    ASSERT_FALSE(direction);
    EXPECT_EQ(direction.error(), "test.obj:5: expected a non-zero direction after 'd'");

    auto flags = parse_obj(triangle + "d 0 0 -1\ni 90\na 0 2 0\nl 100\n", ThesisRole::Rotating);
    ASSERT_FALSE(flags);
    EXPECT_EQ(flags.error(), "test.obj:7: expected three 0/1 axis flags, not all 0, after 'a'");
}

TEST(ThesisObj, RejectsBrokenFaces) {
    auto missing_vertex = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", ThesisRole::Object);
    ASSERT_FALSE(missing_vertex);
    EXPECT_EQ(missing_vertex.error(), "test.obj:4: vertex 9 does not exist (the file has 3)");

    auto missing_texcoord = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", ThesisRole::Object);
    ASSERT_FALSE(missing_texcoord);
    EXPECT_EQ(missing_texcoord.error(), "test.obj:5: texture coordinate 2 does not exist (the file has 1)");

    auto garbage = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", ThesisRole::Object);
    ASSERT_FALSE(garbage);
    EXPECT_NE(garbage.error().find("test.obj:4: expected vertex references"), std::string::npos) << garbage.error();

    auto too_far_back = parse_obj("v 0 0 0\nf -1 -2 -3\n", ThesisRole::Object);
    EXPECT_FALSE(too_far_back);

    auto two_corners = parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", ThesisRole::Object);
    ASSERT_FALSE(two_corners);
    EXPECT_EQ(two_corners.error(), "test.obj:3: expected at least 3 vertices after 'f'");

    auto no_faces = parse_obj("v 0 0 0\n", ThesisRole::Object);
    ASSERT_FALSE(no_faces);
    EXPECT_EQ(no_faces.error(), "test.obj: the file has no faces ('f' lines)");
}

TEST(ThesisObj, RejectsARepeatedElementLine) {
    auto obj = parse_obj(triangle + "c 0 0 0\ne 1 2 3\nc 1 1 1\n", ThesisRole::Portal);
    ASSERT_FALSE(obj);
    EXPECT_EQ(obj.error(), "test.obj:7: a second 'c' line (the first is on line 5)");
}

// ---- the MTL dialect ------------------------------------------------------------------------

TEST(ThesisMtl, ReadsTheFourNumbers) {
    auto material = parse_mtl("newmtl stone\nka 0.3\nKD 0.8\nks 0.4\nns 25\nmap_Kd rock.png\n");
    ASSERT_TRUE(material) << material.error();
    EXPECT_EQ(material->ka, 0.3);
    EXPECT_EQ(material->kd, 0.8);
    EXPECT_EQ(material->ks, 0.4);
    EXPECT_EQ(material->ns, 25);
}

TEST(ThesisMtl, ReadsGreysOfThreeNumbers) {
    // As the thesis' own files write them, CRLF line ends included.
    auto material = parse_mtl("ka 0.1 0.1 0.1\r\nkd 0.6 0.6 0.6\r\nks 0.3 0.3 0.3\r\nns 20.0\r\n");
    ASSERT_TRUE(material) << material.error();
    EXPECT_EQ(material->ka, 0.1);
    EXPECT_EQ(material->kd, 0.6);
    EXPECT_EQ(material->ks, 0.3);
    EXPECT_EQ(material->ns, 20);
}

TEST(ThesisMtl, ReportsBadAndMissingLines) {
    auto two_numbers = parse_mtl("ka 0.3 0.3\n");
    ASSERT_FALSE(two_numbers);
    EXPECT_EQ(two_numbers.error(), "test.mtl:1: expected 1 or 3 numbers after 'ka', got \"0.3 0.3\"");

    auto shininess = parse_mtl("ns 1 1 1\n");
    ASSERT_FALSE(shininess);
    EXPECT_EQ(shininess.error(), "test.mtl:1: expected 1 number after 'ns', got \"1 1 1\"");

    auto negative = parse_mtl("ka 1\nkd -1\n");
    ASSERT_FALSE(negative);
    EXPECT_EQ(negative.error(), "test.mtl:2: expected numbers >= 0 after 'kd'");

    auto missing = parse_mtl("ka 1\nkd 1\nks 1\n");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error(), "test.mtl: missing the 'ns' line; expected ka, kd, ks and ns");
}

}  // namespace
}  // namespace bolyai
