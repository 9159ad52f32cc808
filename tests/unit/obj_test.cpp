// OBJ files as tools write them (scene/obj.h): polygons of any size, negative indices, vn,
// smooth normals by crease angle where a file has none, materials per face group, degenerate
// triangles dropped with one warning; and the meshes made elsewhere in ../shared/models.
#include "scene/obj.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <algorithm>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "scene/load.h"
#include "scene/mesh.h"
#include "shared_files.h"
#include "uv_sphere.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;
const fs::path data_dir = fs::path(BOLYAI_SOURCE_DIR) / "tests/data/obj";

// An OBJ written to a file of its own, removed afterwards.
class ObjText {
public:
    explicit ObjText(const std::string& text)
        : path_(fs::temp_directory_path() / ("bolyai-obj-" + std::to_string(std::random_device{}()) + ".obj")) {
        std::ofstream(path_, std::ios::binary) << text;
    }
    ~ObjText() { fs::remove(path_); }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

double signed_area_z(const TriangleMesh& mesh) {
    double area = 0;
    for (const glm::uvec3& t : mesh.triangles)
        area += 0.5 * glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]).z;
    return area;
}

TEST(Obj, PolygonsOfAnySizeAreTriangulatedWhole) {
    // A convex 600-gon (a fan) and a star of 400 points (ears): n - 2 triangles each, covering
    // their areas with the polygon's winding.
    std::ostringstream obj;
    const int circle = 600, star = 400;
    for (int i = 0; i < circle; ++i)
        obj << "v " << std::cos(2 * std::numbers::pi * i / circle) << ' ' << std::sin(2 * std::numbers::pi * i / circle) << " 0\n";
    for (int i = 0; i < star; ++i) {
        const double radius = i % 2 == 0 ? 1 : 0.4, angle = 2 * std::numbers::pi * i / star;
        obj << "v " << 5 + radius * std::cos(angle) << ' ' << radius * std::sin(angle) << " 0\n";
    }
    obj << "f";
    for (int i = 1; i <= circle; ++i) obj << ' ' << i;
    obj << "\nf";
    for (int i = 1; i <= star; ++i) obj << ' ' << circle + i;
    obj << '\n';
    ObjText file(obj.str());
    auto read = read_obj_file(file.path(), {0});
    ASSERT_TRUE(read) << read.error();
    ASSERT_EQ(read->parts.size(), 1u);
    const TriangleMesh& mesh = read->parts[0].mesh;
    EXPECT_EQ(mesh.triangles.size(), std::size_t(circle - 2 + star - 2));
    TriangleMesh disc, points;
    disc.positions = points.positions = mesh.positions;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        (mesh.source_lines[t] == circle + star + 1 ? disc : points).triangles.push_back(mesh.triangles[t]);
        const glm::uvec3 tri = mesh.triangles[t];
        EXPECT_GT(glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x], mesh.positions[tri.z] - mesh.positions[tri.x]).z, 0)
            << "triangle " << t << " is turned over";
    }
    EXPECT_NEAR(signed_area_z(disc), 0.5 * circle * std::sin(2 * std::numbers::pi / circle), 1e-4);
    // The star: 400 triangles from its centre, between a point of radius 1 and one of 0.4.
    EXPECT_NEAR(signed_area_z(points), star * 0.5 * 1 * 0.4 * std::sin(2 * std::numbers::pi / star), 1e-4);
}

TEST(Obj, NegativeIndicesCountBackFromTheLast) {
    ObjText positive("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\nf 1/1 2/2 3/2 4/1\n");
    ObjText negative("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\nf -4/-2 -3/-1 -2/-1 -1/-2\n");
    auto a = read_obj(positive.path()), b = read_obj(negative.path());
    ASSERT_TRUE(a) << a.error();
    ASSERT_TRUE(b) << b.error();
    EXPECT_EQ(a->positions, b->positions);
    EXPECT_EQ(a->uvs, b->uvs);
    EXPECT_EQ(a->triangles, b->triangles);
}

TEST(Obj, FileNormalsAreKeptAndSplitVertices) {
    // Two triangles sharing an edge, their normals leaning apart: the shared corners carry the
    // normal each face names, so they are two vertices each.
    ObjText file("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 2\nvn 0.6 0 0.8\n"
                 "f 1//1 2//1 3//1\nf 2//2 4//2 3//2\n");
    auto read = read_obj(file.path());
    ASSERT_TRUE(read) << read.error();
    // read_obj merges for portals and regions, which are not shaded: no normals there.
    EXPECT_TRUE(read->normals.empty());
    auto parts = read_obj_file(file.path());
    ASSERT_TRUE(parts) << parts.error();
    const TriangleMesh& mesh = parts->parts[0].mesh;
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    EXPECT_EQ(mesh.positions.size(), 6u);
    for (unsigned v : {mesh.triangles[0].x, mesh.triangles[0].y, mesh.triangles[0].z}) EXPECT_EQ(mesh.normals[v], glm::vec3(0, 0, 1));
    for (unsigned v : {mesh.triangles[1].x, mesh.triangles[1].y, mesh.triangles[1].z})
        EXPECT_EQ(mesh.normals[v], glm::vec3(0.6f, 0, 0.8f));
}

TEST(Obj, SmoothNormalsByCreaseAngleWhereTheFileHasNone) {
    ObjText sphere(uv_sphere_obj(24, 48));
    auto smooth = read_obj_file(sphere.path());
    ASSERT_TRUE(smooth) << smooth.error();
    const TriangleMesh& mesh = smooth->parts[0].mesh;
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    // On a unit sphere the true normal is the position: worked out normals are within 1 degree.
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        EXPECT_GT(glm::dot(mesh.normals[v], glm::normalize(mesh.positions[v])), std::cos(glm::radians(1.0f))) << v;
    // Vertices are shared, not split per face: one per sphere point (the poles' 48 copies each
    // stay, as the file has them).
    EXPECT_EQ(mesh.positions.size(), std::size_t(25 * 48));

    auto flat = read_obj_file(sphere.path(), {0});
    ASSERT_TRUE(flat) << flat.error();
    EXPECT_TRUE(flat->parts[0].mesh.normals.empty());

    // A cube's faces meet at 90 degrees, beyond the default crease of 60: shaded flat, so it
    // keeps no normals (and renders as it always did).
    auto cube = read_obj_file(data_dir / "two-materials.obj");
    ASSERT_TRUE(cube) << cube.error();
    for (const ObjPart& part : cube->parts) EXPECT_TRUE(part.mesh.normals.empty());
    // With a crease beyond 90 degrees its corners are rounded, across its two materials.
    auto rounded = read_obj_file(data_dir / "two-materials.obj", {120});
    ASSERT_TRUE(rounded) << rounded.error();
    ASSERT_FALSE(rounded->parts[0].mesh.normals.empty());
    EXPECT_NEAR(std::abs(rounded->parts[0].mesh.normals[0].x), 1 / std::sqrt(3.0f), 1e-5);
}

TEST(Obj, DegenerateTrianglesAreDroppedWithOneWarning) {
    // The poles: 2 x 48 triangles of zero area, among 24 x 48 quads.
    ObjText sphere(uv_sphere_obj(24, 48));
    auto read = read_obj_file(sphere.path());
    ASSERT_TRUE(read) << read.error();
    EXPECT_EQ(read->degenerate_triangles, 96u);
    EXPECT_EQ(read->parts[0].mesh.triangles.size(), 24u * 48 * 2 - 96);
    ASSERT_EQ(read->warnings.size(), 1u);
    EXPECT_EQ(read->warnings[0], sphere.path().string() + ": dropped 96 degenerate triangles (zero area)");
    for (std::size_t t = 0; t < read->parts[0].mesh.triangles.size(); ++t)
        EXPECT_FALSE(is_degenerate_triangle(read->parts[0].mesh, t));
}

TEST(Obj, MaterialsPerFaceGroup) {
    auto read = read_obj_file(data_dir / "two-materials.obj");
    ASSERT_TRUE(read) << read.error();
    ASSERT_EQ(read->materials.size(), 2u);
    ASSERT_EQ(read->parts.size(), 2u);
    const ObjMaterial& painted = read->materials[read->parts[0].material];
    EXPECT_EQ(painted.name, "painted");
    EXPECT_EQ(painted.diffuse, glm::vec3(0.8f, 0.1f, 0.1f));
    EXPECT_EQ(painted.specular, glm::vec3(0.5f, 0.5f, 0.2f));
    EXPECT_EQ(painted.shininess, 96);
    EXPECT_TRUE(painted.diffuse_map.empty());
    const ObjMaterial& textured = read->materials[read->parts[1].material];
    EXPECT_EQ(textured.name, "textured");
    EXPECT_EQ(textured.diffuse_map, data_dir / "checker.png");
    EXPECT_EQ(read->parts[0].mesh.triangles.size(), 8u);  // four quads
    EXPECT_EQ(read->parts[1].mesh.triangles.size(), 4u);  // two, by negative indices
    // The two parts make the closed cube.
    EXPECT_TRUE(check_mesh_closed(merge_meshes({&read->parts[0].mesh, &read->parts[1].mesh}), "cube").ok());
    EXPECT_TRUE(read->warnings.empty());
}

TEST(Obj, BrokenFacesNameTheirLine) {
    struct Case {
        const char* text;
        std::string message;
    };
    const Case cases[] = {
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\n# a comment\nf 1 2 9\n", ":5: vertex 9 does not exist (the file has 3)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", ":5: texture coordinate 2 does not exist (the file has 1)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", ":4: a face needs at least 3 vertices, got 2"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", ":4: face corner 3 is not a valid reference"},
        {"v 0 0 0\nf -1 -2 -3\n", ":2: face corner 2 is not a valid reference"},
        {"v 0 0 0\n", ": the OBJ file has no faces"},
        {"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n", ": every face has zero area"},
    };
    for (const Case& c : cases) {
        ObjText file(c.text);
        auto read = read_obj_file(file.path());
        ASSERT_FALSE(read) << c.text;
        EXPECT_EQ(read.error().substr(0, file.path().string().size() + c.message.size()), file.path().string() + c.message)
            << read.error();
    }
}

// Read ahead, a file is what reading it then gives, once per request; others are read when asked.
TEST(Obj, ReadAheadHandsOverWhatReadingGives) {
    ObjText sphere(uv_sphere_obj(12, 24)), broken("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    ObjReadAhead ahead({{sphere.path(), {}}, {sphere.path(), {0}}, {broken.path(), {}}});
    auto normals_of = [](const Expected<ObjFile>& file) { return file->parts[0].mesh.normals; };
    for (int twice = 0; twice < 2; ++twice) {
        auto smooth = ahead.take(sphere.path(), {});
        ASSERT_TRUE(smooth) << smooth.error();
        EXPECT_EQ(normals_of(smooth), normals_of(read_obj_file(sphere.path())));
        EXPECT_EQ(smooth->parts[0].mesh.positions, read_obj_file(sphere.path())->parts[0].mesh.positions);
    }
    auto flat = ahead.take(sphere.path(), {0});
    ASSERT_TRUE(flat) << flat.error();
    EXPECT_TRUE(flat->parts[0].mesh.normals.empty());
    auto failed = ahead.take(broken.path(), {});
    ASSERT_FALSE(failed);
    EXPECT_EQ(failed.error(), read_obj_file(broken.path()).error());
}

// ---- meshes made elsewhere ------------------------------------------------------------------

TEST(ObjFromElsewhere, SpotAsTrianglesAndAsQuadsIsOneSmoothSurface) {
    fs::path models;
    ASSERT_NO_FATAL_FAILURE(require_shared("models", models));
    auto triangles = read_obj_file(models / "spot/spot_triangulated.obj");
    auto quads = read_obj_file(models / "spot/spot_quadrangulated.obj");
    ASSERT_TRUE(triangles) << triangles.error();
    ASSERT_TRUE(quads) << quads.error();
    ASSERT_EQ(triangles->parts.size(), 1u);
    ASSERT_EQ(quads->parts.size(), 1u);
    const TriangleMesh &t = triangles->parts[0].mesh, &q = quads->parts[0].mesh;
    EXPECT_EQ(t.triangles.size(), 5856u);
    EXPECT_EQ(q.triangles.size(), 2u * 2928);
    EXPECT_EQ(t.uvs.size(), t.positions.size());
    ASSERT_EQ(t.normals.size(), t.positions.size());
    ASSERT_EQ(q.normals.size(), q.positions.size());
    EXPECT_TRUE(check_mesh_closed(t, "spot").ok());  // a manifold, genus-0 surface (its README)
    // Where both tessellations have a vertex, their smooth normals agree within 25 degrees,
    // but at the few sharp points (horns, ears) where one of them meets the crease angle and
    // the other does not: 13 of 1465 positions when measured.
    std::map<std::array<float, 3>, glm::vec3> at;
    for (std::size_t v = 0; v < t.positions.size(); ++v) at[{t.positions[v].x, t.positions[v].y, t.positions[v].z}] = t.normals[v];
    std::map<std::array<float, 3>, bool> agree;
    for (std::size_t v = 0; v < q.positions.size(); ++v) {
        const std::array<float, 3> key{q.positions[v].x, q.positions[v].y, q.positions[v].z};
        auto found = at.find(key);
        if (found != at.end()) agree[key] = glm::dot(found->second, q.normals[v]) > std::cos(glm::radians(25.0f));
    }
    const auto agreeing = std::count_if(agree.begin(), agree.end(), [](const auto& entry) { return entry.second; });
    EXPECT_GT(agree.size(), 1000u);
    EXPECT_GT(double(agreeing), 0.98 * double(agree.size())) << agreeing << " of " << agree.size();
}

TEST(ObjFromElsewhere, TheBunnyScanLoadsSmooth) {
    fs::path models;
    ASSERT_NO_FATAL_FAILURE(require_shared("models", models));
    auto bunny = read_obj_file(models / "stanford-bunny.obj");
    ASSERT_TRUE(bunny) << bunny.error();
    ASSERT_EQ(bunny->parts.size(), 1u);
    const TriangleMesh& mesh = bunny->parts[0].mesh;
    EXPECT_EQ(mesh.triangles.size() + bunny->degenerate_triangles, 69451u);
    // Of the scan's 35947 points, those on some triangle with an area.
    EXPECT_GT(mesh.positions.size(), 35000u);
    EXPECT_LE(mesh.positions.size(), 35947u);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(glm::length(n), 1, 1e-5);
    EXPECT_TRUE(check_mesh_geometry(mesh, "bunny").ok());
}

// ---- in a scene file ------------------------------------------------------------------------

class SceneWithObj : public ::testing::Test {
protected:
    void SetUp() override {
        folder_ = fs::temp_directory_path() / ("bolyai-obj-scene-" + std::to_string(std::random_device{}()));
        fs::create_directories(folder_);
        for (const char* file : {"two-materials.obj", "two-materials.mtl", "checker.png"}) fs::copy(data_dir / file, folder_ / file);
    }
    void TearDown() override { fs::remove_all(folder_); }
    Expected<Scene> load(const std::string& objects) {
        std::ofstream(folder_ / "scene.json")
            << R"({"format": "bolyai-scene/1", "name": "obj", "materials": {"grey": {"albedo": [0.5, 0.5, 0.5]}}, "objects": )"
            << objects << "}";
        return load_scene(folder_ / "scene.json");
    }
    fs::path folder_;
};

TEST_F(SceneWithObj, AnObjectTakesTheFilesMaterialsUnlessTheSceneGivesOne) {
    auto own = load(R"([{"name": "cube", "mesh": {"obj": "two-materials.obj"}}])");
    ASSERT_TRUE(own) << own.error();
    ASSERT_EQ(own->objects.size(), 2u);
    EXPECT_EQ(own->objects[0].name, "cube/painted");
    const Material& painted = own->materials[own->objects[0].material];
    EXPECT_EQ(painted.albedo, glm::vec3(0.8f, 0.1f, 0.1f));
    EXPECT_NEAR(painted.ks, 0.4, 1e-6);  // the mean of Ks 0.5 0.5 0.2
    EXPECT_EQ(painted.ns, 96);
    EXPECT_EQ(painted.texture, -1);
    const Material& textured = own->materials[own->objects[1].material];
    ASSERT_GE(textured.texture, 0);
    EXPECT_EQ(own->textures[textured.texture].image.width, 8);

    auto given = load(R"([{"name": "cube", "material": "grey", "mesh": {"obj": "two-materials.obj"}}])");
    ASSERT_TRUE(given) << given.error();
    for (const SceneObject& object : given->objects) EXPECT_EQ(given->materials[object.material].name, "grey");
}

TEST_F(SceneWithObj, WithoutMaterialsTheSceneMustGiveOne) {
    std::ofstream(folder_ / "plain.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    auto scene = load(R"([{"name": "plain", "mesh": {"obj": "plain.obj"}}])");
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.error(), (folder_ / "scene.json").string() +
                                 ": at /objects/0: missing field 'material': plain.obj names no materials of its own (mtllib, usemtl)");
}

TEST_F(SceneWithObj, DroppedTrianglesAreOneWarningOfTheScene) {
    std::ofstream(folder_ / "sliver.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 2 4 1\n";
    auto scene = load(R"([{"material": "grey", "mesh": {"obj": "sliver.obj", "crease_deg": 30}}])");
    ASSERT_TRUE(scene) << scene.error();
    ASSERT_EQ(scene->warnings.size(), 1u);
    EXPECT_EQ(scene->warnings[0], (folder_ / "sliver.obj").string() + ": dropped 2 degenerate triangles (zero area)");
    EXPECT_EQ(scene->objects[0].mesh.triangles.size(), 1u);
    auto bad_crease = load(R"([{"material": "grey", "mesh": {"obj": "sliver.obj", "crease_deg": 200}}])");
    ASSERT_FALSE(bad_crease);
    EXPECT_NE(bad_crease.error().find("/objects/0/mesh/crease_deg: expected an angle from 0 to 180 degrees"), std::string::npos);
}

}  // namespace
}  // namespace bolyai
