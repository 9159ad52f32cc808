#include <gtest/gtest.h>

#include "scene/mesh.h"

namespace bolyai {
namespace {

glm::vec3 normal_of(const TriangleMesh& mesh, std::size_t t) {
    const auto& tri = mesh.triangles[t];
    return glm::normalize(glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x], mesh.positions[tri.z] - mesh.positions[tri.x]));
}

TEST(Mesh, BoxFacesPointOutwardOrInward) {
    for (Facing facing : {Facing::Outward, Facing::Inward}) {
        TriangleMesh box = make_box({-1, -2, -3}, {1, 2, 3}, {}, facing, 0);
        ASSERT_EQ(box.triangles.size(), 12u);
        for (std::size_t t = 0; t < box.triangles.size(); ++t) {
            const auto& tri = box.triangles[t];
            glm::vec3 centre = (box.positions[tri.x] + box.positions[tri.y] + box.positions[tri.z]) / 3.0f;
            float outward = glm::dot(normal_of(box, t), centre);
            EXPECT_EQ(outward > 0, facing == Facing::Outward) << "triangle " << t;
        }
        EXPECT_TRUE(check_mesh_closed(box, "box").ok());
    }
}

TEST(Mesh, OpenBoxIsNotClosed) {
    BoxFaces faces;
    faces.present[5] = false;
    TriangleMesh tunnel = make_box({0, 0, 0}, {1, 1, 1}, faces, Facing::Inward, 0);
    auto closed = check_mesh_closed(tunnel, "tunnel");
    ASSERT_FALSE(closed.ok());
    EXPECT_NE(closed.error().find("tunnel: the region's mesh is not closed"), std::string::npos) << closed.error();
}

TEST(Mesh, ConvexWindingOfClosedConvexMeshesOnly) {
    EXPECT_EQ(convex_winding(make_box({-1, -2, -3}, {1, 2, 3}, {}, Facing::Outward, 0)), 1);
    EXPECT_EQ(convex_winding(make_box({-1, -2, -3}, {1, 2, 3}, {}, Facing::Inward, 0)), -1);
    BoxFaces open;
    open.present[5] = false;
    EXPECT_EQ(convex_winding(make_box({0, 0, 0}, {1, 1, 1}, open, Facing::Outward, 0)), 0);
    EXPECT_EQ(convex_winding(make_quad({0, 0, 0}, {1, 0, 1}, 1, true, 0)), 0);
    // Two boxes in one mesh: closed, but no convex solid.
    TriangleMesh two = make_box({0, 0, 0}, {1, 1, 1}, {}, Facing::Outward, 0);
    const TriangleMesh other = make_box({2, 0, 0}, {3, 1, 1}, {}, Facing::Outward, 0);
    const auto first = std::uint32_t(two.positions.size());
    two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
    for (glm::uvec3 triangle : other.triangles) two.triangles.push_back(triangle + first);
    ASSERT_TRUE(check_mesh_closed(two, "two boxes").ok());
    EXPECT_EQ(convex_winding(two), 0);
}

TEST(Mesh, QuadNormalAndTiledUvs) {
    TriangleMesh floor = make_quad({-400, -100, -600}, {400, -100, 100}, 1, true, 200);
    EXPECT_NEAR(normal_of(floor, 0).y, 1, 1e-6);
    EXPECT_NEAR(normal_of(floor, 1).y, 1, 1e-6);
    // 800 units wide at 200 units per repeat: the texture repeats 4 times across.
    float min_u = 1e9f, max_u = -1e9f;
    for (auto uv : floor.uvs) min_u = std::min(min_u, uv.x), max_u = std::max(max_u, uv.x);
    EXPECT_FLOAT_EQ(max_u - min_u, 4);
    TriangleMesh down = make_quad({0, 0, 0}, {1, 0, 1}, 1, false, 0);
    EXPECT_NEAR(normal_of(down, 0).y, -1, 1e-6);
}

TEST(Mesh, DegenerateTriangleIsReportedWithItsLine) {
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    mesh.triangles = {{0, 1, 2}};
    mesh.source_lines = {7};
    auto checked = check_mesh_geometry(mesh, "room.obj");
    ASSERT_FALSE(checked.ok());
    EXPECT_NE(checked.error().find("room.obj:7: degenerate triangle"), std::string::npos) << checked.error();
}

TEST(Mesh, OverlapOfClosedMeshes) {
    TriangleMesh a = make_box({0, 0, 0}, {2, 2, 2}, {}, Facing::Outward, 0);
    EXPECT_TRUE(closed_meshes_overlap(a, make_box({1, 1, 1}, {3, 3, 3}, {}, Facing::Outward, 0)));      // crossing
    EXPECT_TRUE(closed_meshes_overlap(a, make_box({0.5, 0.5, 0.5}, {1, 1, 1}, {}, Facing::Outward, 0)));  // inside
    EXPECT_TRUE(closed_meshes_overlap(a, a));                                                           // identical
    EXPECT_FALSE(closed_meshes_overlap(a, make_box({2, 0, 0}, {4, 2, 2}, {}, Facing::Outward, 0)));     // touching
    EXPECT_FALSE(closed_meshes_overlap(a, make_box({5, 5, 5}, {6, 6, 6}, {}, Facing::Outward, 0)));     // apart
}

}  // namespace
}  // namespace bolyai
