// bolyai import-thesis: the thesis' OBJ/MTL dialect, the composition table, and agreement of the
// imported fixtures (tests/data/thesis) with the authored scenes (scenes/thesis).
#include "scene/thesis_import.h"

#include <algorithm>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path source_dir = BOLYAI_SOURCE_DIR;
const fs::path fixtures_dir = source_dir / "tests/data/thesis";
const fs::path authored_dir = source_dir / "scenes/thesis";

const char* const scene_files[] = {"1-3d-portal.json",       "2-simple-portal.json",    "3-infinite-tunnel.json",
                                   "4-compressed-tunnel.json", "5-expanded-tunnel.json", "6-shrinking-tunnel.json",
                                   "7-rotating-tunnel.json", "8-rotating-tunnel-2.json"};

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

// Imports the fixtures once for all tests that only read the result.
class ImportedFixtures : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        out_ = new TemporaryFolder;
        auto written = import_thesis(fixtures_dir, out_->path());
        ASSERT_TRUE(written) << written.error();
        written_ = new std::vector<fs::path>(written.value());
    }
    static void TearDownTestSuite() {
        delete written_;
        delete out_;
    }
    static json scene(int number) { return read_json(out_->path() / scene_files[number - 1]); }

    static TemporaryFolder* out_;
    static std::vector<fs::path>* written_;
};
TemporaryFolder* ImportedFixtures::out_ = nullptr;
std::vector<fs::path>* ImportedFixtures::written_ = nullptr;

TEST_F(ImportedFixtures, WritesEightScenesWithTheirObjFiles) {
    ASSERT_EQ(written_->size(), 8u);
    for (std::size_t s = 0; s < 8; ++s) {
        EXPECT_EQ((*written_)[s], out_->path() / scene_files[s]);
        json scene = read_json((*written_)[s]);
        EXPECT_EQ(scene["format"], "bolyai-scene/1");
        for (const char* list : {"objects", "portals", "regions"})
            for (const json& entry : scene[list])
                EXPECT_TRUE(fs::exists(out_->path() / entry["mesh"]["obj"].get<std::string>())) << entry.dump();
    }
}

TEST_F(ImportedFixtures, CleanObjKeepsOnlyGeometryAndComments) {
    std::istringstream obj(read_text(out_->path() / "6/scaling.obj"));
    int faces = 0;
    for (std::string line; std::getline(obj, line);) {
        std::string keyword = line.substr(0, line.find(' '));
        EXPECT_TRUE(keyword == "#" || keyword == "v" || keyword == "vt" || keyword == "f") << line;
        faces += keyword == "f";
    }
    EXPECT_EQ(faces, 6);
}

TEST_F(ImportedFixtures, Scene1PortalAndLights) {
    json imported = scene(1);
    ASSERT_EQ(imported["portals"].size(), 1u);
    EXPECT_EQ(imported["portals"][0]["centre"], json({-150, 0, 150}));
    EXPECT_EQ(imported["portals"][0]["exit"], json({-150, 0, -400}));
    ASSERT_EQ(imported["lights"].size(), 3u);
    EXPECT_EQ(imported["lights"][0]["type"], "point");
    EXPECT_EQ(imported["lights"][0]["position"], json({100, 100, -150}));
    EXPECT_NEAR(imported["lights"][0]["intensity"].get<double>(), 549019.6078, 1e-3);  // 7000 * 2e4 / 255
    EXPECT_EQ(imported["lights"][1]["type"], "distant");
    EXPECT_EQ(imported["lights"][1]["direction"], json({-1, -1, -1}));
    EXPECT_NEAR(imported["lights"][1]["intensity"].get<double>(), 0.31373, 1e-5);  // 80 / 255
}

TEST_F(ImportedFixtures, Scene1CubeMaterialComesFromItsMtl) {
    json cube = scene(1)["materials"]["cube"];
    EXPECT_EQ(cube["texture"], "bricks");
    EXPECT_DOUBLE_EQ(cube["ka"].get<double>(), 1);
    EXPECT_DOUBLE_EQ(cube["kd"].get<double>(), 0.9);
    EXPECT_DOUBLE_EQ(cube["ks"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(cube["ns"].get<double>(), 40);
}

TEST_F(ImportedFixtures, Scene2KeepsTheThesisExitAndEyeAtTheOrigin) {
    json imported = scene(2);
    EXPECT_EQ(imported["portals"][0]["exit"], json({10000, 25, 0}));
    EXPECT_EQ(imported["floor_y"], -100);
    EXPECT_EQ(imported["eye_height"], 100);
}

TEST_F(ImportedFixtures, Scene4CompressedAndScene5Stretched) {
    json compressed = scene(4)["regions"][0];
    EXPECT_EQ(compressed["kind"], "warped");
    EXPECT_EQ(compressed["mode"], "compressed");
    EXPECT_EQ(compressed["intensity"], 3);
    EXPECT_EQ(compressed["axis"], json({0, 0, -1}));
    json stretched = scene(5)["regions"][0];
    EXPECT_EQ(stretched["mode"], "stretched");
    EXPECT_DOUBLE_EQ(stretched["intensity"].get<double>(), 0.8);
}

TEST_F(ImportedFixtures, Scene6Scaling) {
    json region = scene(6)["regions"][0];
    EXPECT_EQ(region["kind"], "scaling");
    EXPECT_EQ(region["axis"], json({0, 0, -1}));
    EXPECT_DOUBLE_EQ(region["final_size"].get<double>(), 0.3);
    EXPECT_EQ(region["length"], 390);
    EXPECT_EQ(region["ceiling"], 205);
}

TEST_F(ImportedFixtures, Scene7RollsHalfATurn) {
    json region = scene(7)["regions"][0];
    EXPECT_EQ(region["kind"], "rotating");
    EXPECT_EQ(region["axis"], json({0, 0, -1}));
    EXPECT_EQ(region["angle_deg"], 180);
    EXPECT_EQ(region["body_axis"], json({0, 0, 1}));
    EXPECT_EQ(region["length"], 590);
}

TEST_F(ImportedFixtures, Scene8HasTwoYawingRegions) {
    json regions = scene(8)["regions"];
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_EQ(regions[0]["axis"], json({0, 0, -1}));
    EXPECT_EQ(regions[1]["axis"], json({-1, 0, 0}));
    for (const json& region : regions) {
        EXPECT_EQ(region["angle_deg"], 300);
        EXPECT_EQ(region["body_axis"], json({0, 1, 0}));
        EXPECT_EQ(region["length"], 590);
    }
}

// ---- agreement with scenes/thesis ---------------------------------------------------------

// The distinct corner points of meshes: an OBJ's vertices, or those of an inline box or quad
// (a quad's min and max agree in one axis, so its eight combinations are four points).
using Corners = std::set<ThesisVec3>;

void add_corners(Corners& corners, const json& mesh, const fs::path& scene_folder) {
    if (mesh.contains("obj")) {
        auto obj = read_thesis_obj(scene_folder / mesh["obj"].get<std::string>(), ThesisRole::Object);
        ASSERT_TRUE(obj) << obj.error();
        corners.insert(obj->geometry.positions.begin(), obj->geometry.positions.end());
        return;
    }
    const json& shape = mesh.contains("box") ? mesh["box"] : mesh["quad"];
    auto min = shape["min"].get<ThesisVec3>(), max = shape["max"].get<ThesisVec3>();
    for (int corner = 0; corner < 8; ++corner)
        corners.insert({corner & 1 ? max[0] : min[0], corner & 2 ? max[1] : min[1], corner & 4 ? max[2] : min[2]});
}

Corners corners_of(const json& entries, const fs::path& scene_folder) {
    Corners corners;
    for (const json& entry : entries) add_corners(corners, entry["mesh"], scene_folder);
    return corners;
}

json without(json entry, const std::vector<std::string>& keys) {
    for (const std::string& key : keys) entry.erase(key);
    return entry;
}

std::vector<json> material_values(const json& scene) {
    std::vector<json> values;
    for (const json& object : scene["objects"]) values.push_back(scene["materials"][object["material"].get<std::string>()]);
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    return values;
}

TEST_F(ImportedFixtures, AgreesWithTheAuthoredScenes) {
    for (int number = 1; number <= 8; ++number) {
        SCOPED_TRACE(scene_files[number - 1]);
        json authored = read_json(authored_dir / scene_files[number - 1]);
        json imported = scene(number);
        EXPECT_EQ(imported["floor_y"], authored.value("floor_y", -200.0));
        EXPECT_EQ(imported["eye_height"], authored.value("eye_height", 200.0));
        EXPECT_EQ(imported["lights"], authored["lights"]);
        EXPECT_EQ(material_values(imported), material_values(authored));
        EXPECT_EQ(corners_of(imported["objects"], out_->path()), corners_of(authored["objects"], authored_dir));

        json authored_portals = authored.value("portals", json::array());
        ASSERT_EQ(imported["portals"].size(), authored_portals.size());
        for (std::size_t p = 0; p < authored_portals.size(); ++p) {
            // Scene 2's exit is the deliberate fix (SPEC 5): the import keeps the thesis' value.
            std::vector<std::string> differing = {"mesh"};
            if (number == 2) differing.push_back("exit");
            EXPECT_EQ(without(imported["portals"][p], differing), without(authored_portals[p], differing));
            EXPECT_EQ(corners_of(json::array({imported["portals"][p]}), out_->path()),
                      corners_of(json::array({authored_portals[p]}), authored_dir));
        }

        json authored_regions = authored.value("regions", json::array());
        ASSERT_EQ(imported["regions"].size(), authored_regions.size());
        for (std::size_t r = 0; r < authored_regions.size(); ++r) {
            EXPECT_EQ(without(imported["regions"][r], {"mesh"}), without(authored_regions[r], {"mesh"}));
            EXPECT_EQ(corners_of(json::array({imported["regions"][r]}), out_->path()),
                      corners_of(json::array({authored_regions[r]}), authored_dir));
        }
    }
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
            EXPECT_EQ(part.role == ThesisRole::Object, !part.texture.empty()) << scene.folder << "/" << part.file;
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
    EXPECT_EQ(obj.error(), "portal.obj:6: expected 3 numbers after 'e', got \"1 x 2\"");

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

TEST(ThesisMtl, ReportsBadAndMissingLines) {
    auto three_numbers = parse_mtl("ka 0.3 0.3 0.3\n");
    ASSERT_FALSE(three_numbers);
    EXPECT_EQ(three_numbers.error(), "test.mtl:1: expected 1 number after 'ka', got \"0.3 0.3 0.3\"");

    auto negative = parse_mtl("ka 1\nkd -1\n");
    ASSERT_FALSE(negative);
    EXPECT_EQ(negative.error(), "test.mtl:2: expected a number >= 0 after 'kd'");

    auto missing = parse_mtl("ka 1\nkd 1\nks 1\n");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error(), "test.mtl: missing the 'ns' line; expected ka, kd, ks and ns");
}

// ---- errors while importing -----------------------------------------------------------------

TEST(ImportThesis, MissingFileNamesThePath) {
    TemporaryFolder out;
    fs::path nowhere = out.path() / "no-resources";
    auto written = import_thesis(nowhere, out.path() / "scenes");
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(), (nowhere / "1" / "floor.obj").string() + ": no such file");
}

TEST(ImportThesis, MissingMtlNamesThePath) {
    TemporaryFolder work;
    fs::copy(fixtures_dir, work.path() / "resources", fs::copy_options::recursive);
    fs::remove(work.path() / "resources/3/tunnel.mtl");
    auto written = import_thesis(work.path() / "resources", work.path() / "scenes");
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(), (work.path() / "resources/3/tunnel.mtl").string() + ": no such file");
}

TEST(ImportThesis, BadLineInAResourceFileNamesFileAndLine) {
    TemporaryFolder work;
    fs::copy(fixtures_dir, work.path() / "resources", fs::copy_options::recursive);
    fs::path scaling = work.path() / "resources/6/scaling.obj";
    std::string text = read_text(scaling);
    std::size_t length_line = text.find("l 390");
    ASSERT_NE(length_line, std::string::npos);
    text.replace(length_line, 5, "l long");
    std::ofstream(scaling) << text;
    int line = 1 + int(std::count(text.begin(), text.begin() + long(length_line), '\n'));

    auto written = import_thesis(work.path() / "resources", work.path() / "scenes");
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error(),
              scaling.string() + ":" + std::to_string(line) + ": expected 1 number after 'l', got \"long\"");
}

}  // namespace
}  // namespace bolyai
