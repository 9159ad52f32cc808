// The files nobody here wrote, in ../shared beside the repository (CI's clone has it there too):
// the thesis' own resources and renders, meshes made elsewhere. A test that needs them fails,
// naming where it looked, when they are missing; it never skips.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace bolyai {

inline std::filesystem::path shared_path(const std::string& relative) {
    return std::filesystem::path(BOLYAI_SOURCE_DIR).parent_path() / "shared" / relative;
}

// The path, after a fatal failure in the calling test if it does not exist: use as
// ASSERT_NO_FATAL_FAILURE(path = require_shared("models")).
inline void require_shared(const std::string& relative, std::filesystem::path& path) {
    path = shared_path(relative);
    ASSERT_TRUE(std::filesystem::exists(path))
        << path.string() << " is missing: the tests read ../shared beside the repository (the thesis' resources and"
        << " renders, meshes made elsewhere); clone the repository next to it";
}

}  // namespace bolyai
