// The thesis' own scenes, imported from its resources folder as it ships, against what the
// thesis' own renderer draws of them (../shared/thesis-renders, 22 poses of poses.txt and the
// Lambert start views): the same geometry in the same pixels, the same things seen through each
// portal and tunnel. docs/thesis-comparison.md says, pose by pose, what differs and why.
//
// The two renderers agree on geometry and on what each element does, not on brightness, for
// reasons SPEC section 4 gives: the thesis writes its 0..255 sums as they are while Bolyai writes
// sRGB (dark linear values show far brighter here), it reads texture bytes as linear albedo while
// Bolyai decodes sRGB, portals cast its shadows, and it samples the nearest texel. No global
// transfer curve undoes that (the albedo of each texel enters differently), so pictures are
// compared by the order of brightness, not its level: the luminance of 8x8-pixel blocks at
// 400x300, ranked in each picture, and the ranks correlated (Spearman). Undoing sRGB changes no
// rank; a misplaced wall, portal view or texture does.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "render/renderer.h"
#include "scene/load.h"
#include "scene/thesis_import.h"
#include "shared_files.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 400, kHeight = 300, kBlock = 8;

struct Pose {
    int scene;
    std::string tag;  // its file: <scene>-<tag>.jpg
    Shading shading;
    glm::dvec3 position;
    double yaw, pitch;
};

std::vector<Pose> read_poses(const fs::path& renders) {
    std::vector<Pose> poses;
    std::ifstream in(renders / "poses.txt");
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        Pose pose;
        std::string shading;
        words >> pose.scene >> pose.tag >> shading >> pose.position.x >> pose.position.y >> pose.position.z >> pose.yaw >> pose.pitch;
        pose.shading = shading == "lambert" ? Shading::Lambert : Shading::Phong;
        poses.push_back(pose);
        // The *-lambert files: the start pose with Lambert shading, where the thesis rendered one.
        if (pose.tag == "a-start" && fs::exists(renders / (std::to_string(pose.scene) + "-a-start-lambert.jpg")))
            poses.push_back({pose.scene, "a-start-lambert", Shading::Lambert, glm::dvec3(0), 0, 0});
    }
    return poses;
}

// Mean luminance (Rec. 709 weights on the stored values) of each block, for an image of
// kWidth x kHeight or a whole multiple of it (averaged down first).
std::vector<double> block_luminance(const Image8& image) {
    const int scale = image.width / kWidth;
    EXPECT_EQ(image.width, kWidth * scale);
    EXPECT_EQ(image.height, kHeight * scale);
    const int columns = kWidth / kBlock, rows = kHeight / kBlock, side = kBlock * scale;
    std::vector<double> blocks(std::size_t(columns) * rows, 0);
    for (int by = 0; by < rows; ++by)
        for (int bx = 0; bx < columns; ++bx) {
            double sum = 0;
            for (int y = by * side; y < (by + 1) * side; ++y)
                for (int x = bx * side; x < (bx + 1) * side; ++x) {
                    const std::uint8_t* p = image.at(x, y);
                    sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
                }
            blocks[std::size_t(by) * columns + bx] = sum / (side * side);
        }
    return blocks;
}

// Ranks, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& values) {
    std::vector<std::size_t> order(values.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
    std::vector<double> rank(values.size());
    for (std::size_t i = 0; i < order.size();) {
        std::size_t j = i;
        while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
        for (std::size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * double(i + j);
        i = j + 1;
    }
    return rank;
}

double rank_correlation(const Image8& a, const Image8& b) {
    const std::vector<double> x = ranks(block_luminance(a)), y = ranks(block_luminance(b));
    const double mean = 0.5 * double(x.size() - 1);
    double xy = 0, xx = 0, yy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        xy += (x[i] - mean) * (y[i] - mean), xx += (x[i] - mean) * (x[i] - mean), yy += (y[i] - mean) * (y[i] - mean);
    }
    return xy / std::sqrt(xx * yy);
}

class ScratchFolder {
public:
    ScratchFolder() : path_(fs::temp_directory_path() / ("bolyai-renders-" + std::to_string(std::random_device{}()))) {
        fs::create_directories(path_);
    }
    ~ScratchFolder() { fs::remove_all(path_); }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

// The imported scenes, loaded once each, with their renderers.
class ImportedScenes {
public:
    explicit ImportedScenes(const fs::path& folder) : folder_(folder) {}

    Image8 render(const Pose& pose) {
        auto& loaded = loaded_[pose.scene];
        if (!loaded) {
            const ThesisScene& table = thesis_scenes()[pose.scene - 1];
            auto scene = load_scene(folder_ / table.output_file);
            EXPECT_TRUE(scene) << scene.error();
            loaded = std::make_unique<Loaded>(std::move(scene.value()));
        }
        Camera camera;
        camera.position = pose.position - loaded->scene.anchor;
        camera.orientation = orientation_from_yaw_pitch(pose.yaw, pose.pitch);
        camera.fov_deg = 90;
        RenderSettings settings;
        settings.width = kWidth, settings.height = kHeight, settings.shading = pose.shading;
        return loaded->renderer.render(camera, settings);
    }

private:
    struct Loaded {
        explicit Loaded(Scene loaded) : scene(straight_light(std::move(loaded))), renderer(scene) {}
        // The thesis bent no light in rotating regions (they turned bodies only), and Bolyai
        // does (SPEC 3.4): its pictures of scenes 7 and 8 are of the scene without them, so that
        // what is compared is the import's geometry and textures.
        static Scene straight_light(Scene scene) {
            std::erase_if(scene.regions, [](const Region& region) { return region.turns_light(); });
            return scene;
        }
        Scene scene;
        Renderer renderer;
    };
    fs::path folder_;
    std::map<int, std::unique_ptr<Loaded>> loaded_;
};

// The thesis' images are read by the thesis row from the top of their file: with v counted from
// the bottom, as OBJ readers do, every texture would be upside down against the thesis'.
void count_texture_rows_from_the_bottom(const fs::path& folder) {
    for (const auto& file : fs::directory_iterator(folder)) {
        if (file.path().extension() != ".obj") continue;
        std::ifstream in(file.path());
        std::ostringstream flipped;
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("vt ", 0) == 0) {
                std::istringstream words(line.substr(3));
                double u, v;
                words >> u >> v;
                flipped << "vt " << u << ' ' << 1 - v << '\n';
            } else {
                flipped << line << '\n';
            }
        }
        in.close();
        std::ofstream(file.path()) << flipped.str();
    }
}

TEST(ThesisRenders, ImportedScenesDrawWhatTheThesisDraws) {
    fs::path resources, renders;
    ASSERT_NO_FATAL_FAILURE(require_shared("thesis-resources", resources));
    ASSERT_NO_FATAL_FAILURE(require_shared("thesis-renders", renders));
    ScratchFolder imported, flipped;
    ASSERT_TRUE(import_thesis(resources, imported.path()).ok());
    ASSERT_TRUE(import_thesis(resources, flipped.path()).ok());
    count_texture_rows_from_the_bottom(flipped.path() / kThesisFilesFolder);
    ImportedScenes scenes(imported.path()), upside_down(flipped.path());

    const std::vector<Pose> poses = read_poses(renders);
    ASSERT_EQ(poses.size(), 29u);  // 22 poses, 7 of them also in Lambert
    std::vector<Image8> thesis, ours;
    for (const Pose& pose : poses) {
        auto image = read_image(renders / (std::to_string(pose.scene) + "-" + pose.tag + ".jpg"));
        ASSERT_TRUE(image) << image.error();
        thesis.push_back(std::move(image.value()));
        ours.push_back(scenes.render(pose));
    }
    double own_sum = 0, flipped_sum = 0;
    for (std::size_t p = 0; p < poses.size(); ++p) {
        const Pose& pose = poses[p];
        SCOPED_TRACE(std::to_string(pose.scene) + "-" + pose.tag);
        const double own = rank_correlation(ours[p], thesis[p]);
        // 0.78 and more when measured (docs/thesis-comparison.md): the lowest are the views where
        // sRGB output lifts a dark tunnel above the sky (3-b-outside) or a dark doorway (2-b-portal).
        EXPECT_GE(own, 0.75);
        // Each picture is far nearer its own thesis render than those of the scene's other poses
        // (by 0.16 at least when measured): what is tested is where things are, not that
        // pictures of one scene look alike.
        for (std::size_t q = 0; q < poses.size(); ++q) {
            const bool other_view = poses[q].scene == pose.scene && poses[q].tag.substr(0, 1) != pose.tag.substr(0, 1) &&
                                    poses[q].shading == pose.shading;
            if (other_view) {
                EXPECT_GT(own, rank_correlation(ours[p], thesis[q]) + 0.1) << "against " << poses[q].tag;
            }
        }
        const double flipped = rank_correlation(upside_down.render(pose), thesis[p]);
        std::printf("%d-%-16s own %.3f  textures upside down %.3f\n", pose.scene, pose.tag.c_str(), own, flipped);
        own_sum += own;
        flipped_sum += flipped;
    }
    // Upside-down textures lower the agreement in every view (by 0.002 to 1.04 when measured;
    // 0.11 on average, 0.94 against 0.82): the import reads them as the thesis does.
    EXPECT_GT(own_sum / double(poses.size()), flipped_sum / double(poses.size()) + 0.04);
}

}  // namespace
}  // namespace bolyai
