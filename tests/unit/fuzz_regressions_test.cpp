// Inputs the fuzzers (tests/fuzz/) found or that were written against their findings, kept in
// tests/data/fuzz-regressions/<target>/: each must now be answered with the error a user can act on.
#include <gtest/gtest.h>

#include "scene/mesh.h"

namespace bolyai {
namespace {

const std::filesystem::path kRegressions = std::filesystem::path(BOLYAI_SOURCE_DIR) / "tests/data/fuzz-regressions";

// tinyobjloader counts a face's corners in an unsigned char: a face of 300 wrapped to 44, and
// the faces after it were read from the wrong corners without a word.
TEST(FuzzRegressions, ObjFaceWithMoreThan255Corners) {
    auto mesh = read_obj(kRegressions / "obj_mtl/face-with-300-corners.obj");
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.error().find("face-with-300-corners.obj: a face has more than 255 vertices"), std::string::npos)
        << mesh.error();
}

}  // namespace
}  // namespace bolyai
