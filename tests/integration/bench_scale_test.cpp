// `bolyai bench-scale` at a tiny size: what it generates loads as asked, and its report says so.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace bolyai {
namespace {

TEST(BenchScale, GeneratedScenesHaveTheTrianglesAskedForAndEveryRowItsFigures) {
    const std::filesystem::path out = std::filesystem::temp_directory_path() / "bolyai-bench-scale-test";
    std::filesystem::remove_all(out);
    const std::string command = std::string(BOLYAI_BINARY) + " bench-scale --scenes " + BOLYAI_SOURCE_DIR +
                                "/scenes --models " + BOLYAI_SOURCE_DIR + "/../shared/models --triangles 2000 --triangles 20000" +
                                " --frames 2 --size 64x48 --out " + (out / "scale.json").string() + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream file(out / "scale.json");
    const nlohmann::json report = nlohmann::json::parse(file);
    const auto& rows = report["scenes"];
    ASSERT_GE(rows.size(), 4u);  // two generated, (the bunny,) Spot and the tunnel
    for (int i = 0; i < 2; ++i) {
        const double asked = i == 0 ? 2000 : 20000, made = rows[i]["triangles"];
        EXPECT_NEAR(made / asked, 1, 0.1) << rows[i]["scene"];
        EXPECT_EQ(rows[i]["warnings"], 1) << "the spheres' polar triangles of zero area, dropped and counted once";
    }
    for (const auto& row : rows) {
        for (const char* figure : {"setup_ms", "resident_kib", "render_ms_median", "bare_rays_ms_median", "fps"})
            EXPECT_GT(row[figure].get<double>(), 0) << row["scene"] << " " << figure;
        EXPECT_EQ(row["by_portal_depth"].size(), 7u) << row["scene"];
        EXPECT_TRUE(std::filesystem::exists(out / "scale" / (row["scene"].get<std::string>() + ".png"))) << row["scene"];
    }
    for (const char* plot : {"setup.svg", "frame.svg", "memory.svg"}) EXPECT_TRUE(std::filesystem::exists(out / "scale" / plot));
    EXPECT_TRUE(std::filesystem::exists(out / "scale.md"));
    std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace bolyai
