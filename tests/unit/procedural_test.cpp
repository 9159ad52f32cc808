#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "image/procedural.h"

namespace bolyai {
namespace {

constexpr std::array<ProceduralTexture, 5> kAllKinds = {ProceduralTexture::Tiles, ProceduralTexture::Bricks,
                                                        ProceduralTexture::Rock, ProceduralTexture::Wall,
                                                        ProceduralTexture::Checker};
// The kinds that are noise and patterns rather than the exact test checker.
constexpr std::array<ProceduralTexture, 4> kNaturalKinds = {ProceduralTexture::Tiles, ProceduralTexture::Bricks,
                                                            ProceduralTexture::Rock, ProceduralTexture::Wall};

std::string name_of(ProceduralTexture kind) {
    switch (kind) {
    case ProceduralTexture::Tiles: return "tiles";
    case ProceduralTexture::Bricks: return "bricks";
    case ProceduralTexture::Rock: return "rock";
    case ProceduralTexture::Wall: return "wall";
    case ProceduralTexture::Checker: return "checker";
    }
    return "?";
}

// Mean over rows and channels of |a - b| between columns xa and xb.
double column_difference(const Image8& image, int xa, int xb) {
    double sum = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int c = 0; c < image.channels; ++c) sum += std::abs(int(image.at(xa, y)[c]) - int(image.at(xb, y)[c]));
    }
    return sum / (image.height * image.channels);
}

double row_difference(const Image8& image, int ya, int yb) {
    double sum = 0;
    for (int x = 0; x < image.width; ++x) {
        for (int c = 0; c < image.channels; ++c) sum += std::abs(int(image.at(x, ya)[c]) - int(image.at(x, yb)[c]));
    }
    return sum / (image.width * image.channels);
}

struct ChannelMeans {
    double r = 0, g = 0, b = 0;
};

ChannelMeans means(const Image8& image) {
    ChannelMeans m;
    for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
        m.r += image.pixels[i];
        m.g += image.pixels[i + 1];
        m.b += image.pixels[i + 2];
    }
    double n = double(image.pixels.size() / 3);
    return {m.r / n, m.g / n, m.b / n};
}

TEST(Procedural, ParsesNames) {
    for (ProceduralTexture kind : kAllKinds) {
        const Expected<ProceduralTexture> parsed = parse_procedural_texture(name_of(kind));
        ASSERT_TRUE(parsed) << name_of(kind);
        EXPECT_EQ(*parsed, kind) << name_of(kind);
    }
    for (const char* bad : {"", "brick", "Tiles", "marble", "rock "}) {
        const Expected<ProceduralTexture> parsed = parse_procedural_texture(bad);
        ASSERT_FALSE(parsed) << '"' << bad << '"';
        EXPECT_EQ(parsed.error(), "expected one of 'tiles', 'bricks', 'rock', 'wall', 'checker', got '" + std::string(bad) + "'");
    }
}

TEST(Procedural, Sizes) {
    for (ProceduralTexture kind : kAllKinds) {
        for (int size : {1, 2, 37, 64}) {
            Image8 image = generate_texture(kind, size, 7);
            EXPECT_EQ(image.width, size) << name_of(kind);
            EXPECT_EQ(image.height, size) << name_of(kind);
            EXPECT_EQ(image.channels, 3) << name_of(kind);
            EXPECT_EQ(image.pixels.size(), std::size_t(size) * size * 3) << name_of(kind);
        }
        for (int size : {0, -5}) EXPECT_TRUE(generate_texture(kind, size, 7).pixels.empty()) << name_of(kind);
    }
    Image8 sky = generate_star_sky(8, 7);
    EXPECT_EQ(sky.width, 32);
    EXPECT_EQ(sky.height, 24);
    EXPECT_EQ(sky.channels, 3);
    EXPECT_EQ(sky.pixels.size(), 32u * 24 * 3);
    EXPECT_TRUE(generate_star_sky(0, 7).pixels.empty());
    EXPECT_TRUE(generate_star_sky(-1, 7).pixels.empty());
}

// Scene loads take the sky from here: the generated image, made once while it is kept.
TEST(Procedural, SharedStarSkyIsTheGeneratedOneMadeOnce) {
    const std::shared_ptr<const Image8> first = shared_star_sky(48, 99);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->pixels, generate_star_sky(48, 99).pixels);
    EXPECT_EQ(shared_star_sky(48, 99).get(), first.get());
    EXPECT_EQ(shared_star_sky(48, 100)->pixels, generate_star_sky(48, 100).pixels);
    // Once many other skies were asked for, it is made again, the same.
    for (std::uint32_t seed = 200; seed < 210; ++seed) shared_star_sky(8, seed);
    const std::shared_ptr<const Image8> again = shared_star_sky(48, 99);
    EXPECT_NE(again.get(), first.get());
    EXPECT_EQ(again->pixels, first->pixels);
}

TEST(Procedural, DeterministicPerSeed) {
    for (ProceduralTexture kind : kNaturalKinds) {
        Image8 a = generate_texture(kind, 96, 1234);
        Image8 b = generate_texture(kind, 96, 1234);
        Image8 c = generate_texture(kind, 96, 1235);
        EXPECT_EQ(a.pixels, b.pixels) << name_of(kind);
        EXPECT_NE(a.pixels, c.pixels) << name_of(kind);
    }
    // The checker is a fixed test pattern.
    EXPECT_EQ(generate_texture(ProceduralTexture::Checker, 32, 1).pixels,
              generate_texture(ProceduralTexture::Checker, 32, 2).pixels);

    Image8 sky_a = generate_star_sky(48, 99), sky_b = generate_star_sky(48, 99), sky_c = generate_star_sky(48, 100);
    EXPECT_EQ(sky_a.pixels, sky_b.pixels);
    EXPECT_NE(sky_a.pixels, sky_c.pixels);
}

// Wrapping the texture puts column size-1 next to column 0: that pair must differ no more than
// neighbouring columns inside the image do, or the join would show as a line.
TEST(Procedural, WrapsSeamlessly) {
    for (ProceduralTexture kind : kNaturalKinds) {
        for (int size : {128, 97}) {
            Image8 image = generate_texture(kind, size, 5);
            double interior_columns = 0, interior_rows = 0;
            for (int i = 0; i + 1 < size; ++i) {
                interior_columns += column_difference(image, i, i + 1);
                interior_rows += row_difference(image, i, i + 1);
            }
            interior_columns /= size - 1;
            interior_rows /= size - 1;
            double seam_column = column_difference(image, size - 1, 0);
            double seam_row = row_difference(image, size - 1, 0);
            // Joints (grout, mortar) run along the edges of tiles and bricks, where the interior
            // mean includes their sharp borders; the seam pair is inside one joint. A small
            // absolute allowance covers the smooth wall, whose neighbours differ by < 1 level.
            constexpr double kRatio = 2.0, kLevels = 1.0;
            EXPECT_LE(seam_column, kRatio * interior_columns + kLevels) << name_of(kind) << " size " << size;
            EXPECT_LE(seam_row, kRatio * interior_rows + kLevels) << name_of(kind) << " size " << size;
        }
    }
}

TEST(Procedural, LooksLikeItsName) {
    Image8 bricks = generate_texture(ProceduralTexture::Bricks, 128, 3);
    ChannelMeans brick = means(bricks);
    EXPECT_GT(brick.r, brick.g + 30) << "bricks are red-brown";
    EXPECT_GT(brick.g, brick.b - 5);

    Image8 wall = generate_texture(ProceduralTexture::Wall, 128, 3);
    ChannelMeans plaster = means(wall);
    EXPECT_GT(plaster.r, 180) << "plaster is light";
    EXPECT_GT(plaster.r, plaster.b) << "and beige";
    int lo = 255, hi = 0;
    for (std::size_t i = 0; i < wall.pixels.size(); i += 3) {
        lo = std::min<int>(lo, wall.pixels[i]);
        hi = std::max<int>(hi, wall.pixels[i]);
    }
    EXPECT_LT(hi - lo, 40) << "with low contrast";

    Image8 rock = generate_texture(ProceduralTexture::Rock, 128, 3);
    ChannelMeans stone = means(rock);
    EXPECT_GT(stone.r, 50);
    EXPECT_LT(stone.r, 170);
    EXPECT_GE(stone.r, stone.b) << "grey-brown, not blue";

    // 4 x 4 tiles: the grout lines at tile edges are darker than the tile centres.
    Image8 tiles = generate_texture(ProceduralTexture::Tiles, 128, 3);
    for (int edge : {0, 32, 64, 96}) {
        double grout = 0, tile = 0;
        for (int x = 0; x < 128; ++x) {
            grout += tiles.at(x, edge)[0];
            tile += tiles.at(x, edge + 16)[0];
        }
        EXPECT_LT(grout, tile - 128 * 30.0) << "row " << edge;
    }
}

TEST(Procedural, CheckerExactValues) {
    for (int size : {64, 20, 8}) {
        Image8 image = generate_texture(ProceduralTexture::Checker, size, 0);
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                int cell = x * 8 / size + y * 8 / size;
                std::uint8_t expected = cell % 2 == 0 ? 192 : 96;
                for (int c = 0; c < 3; ++c) ASSERT_EQ(image.at(x, y)[c], expected) << size << ": " << x << "," << y;
            }
        }
    }
    Image8 image = generate_texture(ProceduralTexture::Checker, 64, 0);
    EXPECT_EQ(image.at(0, 0)[0], 192);
    EXPECT_EQ(image.at(7, 0)[0], 192);
    EXPECT_EQ(image.at(8, 0)[0], 96);
    EXPECT_EQ(image.at(8, 8)[0], 192);
    EXPECT_EQ(image.at(63, 0)[0], 96);  // 8 cells: an odd cell ends each row, so it tiles
}

// ---------------------------------------------------------------------------------------------
// Cube map layout.

constexpr int kLeft = 0, kFront = 1, kRight = 2, kBack = 3, kTop = 4, kBottom = 5;
constexpr std::array<std::array<int, 2>, 6> kCells = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}, {1, 0}, {1, 2}}};

struct Dir {
    float v[3];
};

Dir normalized(Dir d) {
    float n = std::sqrt(d.v[0] * d.v[0] + d.v[1] * d.v[1] + d.v[2] * d.v[2]);
    return {{d.v[0] / n, d.v[1] / n, d.v[2] / n}};
}

Dir direction(int face, float u, float v) {
    Dir d;
    cube_cross_direction(face, u, v, d.v);
    return normalized(d);
}

float angle(Dir a, Dir b) {
    float c = a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2];
    return std::acos(std::clamp(c, -1.0f, 1.0f));
}

// The direction through the centre of pixel (x, y) of a cross image with faces f texels wide.
Dir cross_pixel_direction(int f, int x, int y) {
    for (int face = 0; face < 6; ++face) {
        if (x / f == kCells[face][0] && y / f == kCells[face][1]) {
            return direction(face, (x % f + 0.5f) / f, (y % f + 0.5f) / f);
        }
    }
    ADD_FAILURE() << "pixel " << x << "," << y << " is in no face";
    return {{0, 0, 0}};
}

TEST(CubeCross, FaceCentresAndAxes) {
    const std::array<Dir, 6> centres = {{{{-1, 0, 0}}, {{0, 0, -1}}, {{1, 0, 0}}, {{0, 0, 1}}, {{0, 1, 0}}, {{0, -1, 0}}}};
    for (int face = 0; face < 6; ++face) {
        Dir d = direction(face, 0.5f, 0.5f);
        EXPECT_LT(angle(d, centres[face]), 1e-6f) << "face " << face;
    }
    // v runs down the side faces and u towards the next face round (front -> right -> back -> left).
    EXPECT_GT(direction(kFront, 0.5f, 0.1f).v[1], 0);
    EXPECT_GT(direction(kFront, 0.9f, 0.5f).v[0], 0);
    EXPECT_GT(direction(kRight, 0.9f, 0.5f).v[2], 0);
    EXPECT_LT(direction(kBack, 0.9f, 0.5f).v[0], 0);
    EXPECT_LT(direction(kLeft, 0.9f, 0.5f).v[2], 0);
    // The side faces follow the documented formulas, e.g. front u = (x/|z| + 1)/2, v = (-y/|z| + 1)/2.
    float d[3] = {0.3f, -0.2f, -0.8f}, u, v;
    EXPECT_EQ(cube_cross_face(d, u, v), kFront);
    EXPECT_NEAR(u, (0.3f / 0.8f + 1) / 2, 1e-6f);
    EXPECT_NEAR(v, (0.2f / 0.8f + 1) / 2, 1e-6f);
    float zero[3] = {0, 0, 0};
    EXPECT_EQ(cube_cross_face(zero, u, v), kFront);
    EXPECT_EQ(u, 0.5f);
    EXPECT_EQ(v, 0.5f);
}

TEST(CubeCross, RoundTrip) {
    for (int face = 0; face < 6; ++face) {
        for (float u = 0.01f; u < 1; u += 0.049f) {
            for (float v = 0.01f; v < 1; v += 0.049f) {
                float d[3], ru, rv;
                cube_cross_direction(face, u, v, d);
                // Scaling the direction must not matter.
                for (float& c : d) c *= 3.7f;
                ASSERT_EQ(cube_cross_face(d, ru, rv), face) << u << "," << v;
                EXPECT_NEAR(ru, u, 1e-5f) << "face " << face;
                EXPECT_NEAR(rv, v, 1e-5f) << "face " << face;
            }
        }
    }
}

// Pixels next to each other across a join in the cross image must look in nearly the same
// direction: within about a texel (2/f radians at most, at a face's centre).
TEST(CubeCross, ImageSeamsJoin) {
    constexpr int f = 64;
    constexpr float kTexel = 2.0f / f;
    struct Seam {
        const char* name;
        int a_face, b_face;
        bool vertical;  // b is below a, else b is right of a
    };
    const Seam seams[] = {{"left|front", kLeft, kFront, false},  {"front|right", kFront, kRight, false},
                          {"right|back", kRight, kBack, false},  {"top/front", kTop, kFront, true},
                          {"front/bottom", kFront, kBottom, true}};
    for (const Seam& seam : seams) {
        for (int k = 0; k < f; ++k) {
            int ax, ay, bx, by;
            if (seam.vertical) {
                ax = bx = kCells[seam.a_face][0] * f + k;
                ay = kCells[seam.a_face][1] * f + f - 1;
                by = kCells[seam.b_face][1] * f;
            } else {
                ay = by = kCells[seam.a_face][1] * f + k;
                ax = kCells[seam.a_face][0] * f + f - 1;
                bx = kCells[seam.b_face][0] * f;
            }
            ASSERT_EQ(std::abs(ax - bx) + std::abs(ay - by), 1) << seam.name;
            EXPECT_LT(angle(cross_pixel_direction(f, ax, ay), cross_pixel_direction(f, bx, by)), kTexel)
                << seam.name << " at " << k;
        }
    }
    // Back's right edge wraps round to left's left edge.
    for (int k = 0; k < f; ++k) {
        int y = f + k;
        EXPECT_LT(angle(cross_pixel_direction(f, 4 * f - 1, y), cross_pixel_direction(f, 0, y)), kTexel) << k;
    }
}

// Every one of the cube's 12 edges, including those not adjacent in the image (top's sides
// and far edge, bottom's): just past a face's edge lies another face's border.
TEST(CubeCross, AllEdgesMeetAnotherFacesBorder) {
    constexpr int f = 64;
    constexpr float kOutside = -0.25f / f;  // a quarter texel beyond the edge
    for (int face = 0; face < 6; ++face) {
        for (int edge = 0; edge < 4; ++edge) {
            for (int k = 0; k < f; ++k) {
                float along = (k + 0.5f) / f;
                float u = edge == 0 ? kOutside : edge == 1 ? 1 - kOutside : along;
                float v = edge == 2 ? kOutside : edge == 3 ? 1 - kOutside : along;
                float inside_u = std::clamp(u, 0.5f / f, 1 - 0.5f / f), inside_v = std::clamp(v, 0.5f / f, 1 - 0.5f / f);
                float d[3], nu, nv;
                cube_cross_direction(face, u, v, d);
                int other = cube_cross_face(d, nu, nv);
                ASSERT_NE(other, face) << "face " << face << " edge " << edge;
                float border = std::min({nu, 1 - nu, nv, 1 - nv});
                EXPECT_LT(border, 1.0f / f) << "face " << face << " edge " << edge << " -> " << other;
                EXPECT_LT(angle(normalized({{d[0], d[1], d[2]}}), direction(face, inside_u, inside_v)), 2.0f / f);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Star sky.

TEST(StarSky, UnusedCellsAreBlackAndStarsShine) {
    constexpr int f = 96;
    Image8 sky = generate_star_sky(f, 11);
    std::vector<int> face_values;
    int brightest = 0;
    for (int y = 0; y < 3 * f; ++y) {
        for (int x = 0; x < 4 * f; ++x) {
            bool used = (y / f == 1) || (x / f == 1);
            const std::uint8_t* p = sky.at(x, y);
            if (!used) {
                ASSERT_EQ(p[0] | p[1] | p[2], 0) << x << "," << y;
                continue;
            }
            int value = std::max({p[0], p[1], p[2]});
            brightest = std::max(brightest, value);
            face_values.push_back(value);
        }
    }
    std::nth_element(face_values.begin(), face_values.begin() + face_values.size() / 2, face_values.end());
    EXPECT_LT(face_values[face_values.size() / 2], 40) << "a night sky is mostly dark";
    EXPECT_GT(brightest, 200) << "with bright stars";
    // The horizon glows faintly blue-violet: blue exceeds red there.
    const std::uint8_t* horizon = sky.at(f + f / 2, f + f / 2);
    EXPECT_GT(horizon[2], horizon[0]);
}

// The sky is a function of direction, so pixels next to each other across a join in the image
// differ about as much as the pixel pairs just inside either face do. Where a join is broken
// (a face flipped, or stars placed per face), stars on one side have no match on the other
// and the join's differences are several times larger. Summed over a few seeds, as stars are
// sparse.
TEST(StarSky, SeamsAreInvisible) {
    constexpr int f = 128;
    struct Join {
        const char* name;
        int ax, ay;          // first pixel of the join on side a
        int across_x, across_y;  // step from side a to side b
        int along_x, along_y;    // step along the join
    };
    const Join joins[] = {
        {"left|front", f - 1, f, 1, 0, 0, 1},       {"front|right", 2 * f - 1, f, 1, 0, 0, 1},
        {"right|back", 3 * f - 1, f, 1, 0, 0, 1},   {"back|left (wrap)", 4 * f - 1, f, 1, 0, 0, 1},
        {"top/front", f, f - 1, 0, 1, 1, 0},        {"front/bottom", f, 2 * f - 1, 0, 1, 1, 0},
    };
    std::vector<Image8> skies;
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) skies.push_back(generate_star_sky(f, seed));

    for (const Join& join : joins) {
        double across = 0, inside = 0;
        for (const Image8& sky : skies) {
            // Pixel i steps from side a (i <= 0) to side b (i >= 1) across the join at k.
            auto value = [&](int k, int i) {
                int x = (join.ax + k * join.along_x + i * join.across_x + 4 * f) % (4 * f);
                int y = join.ay + k * join.along_y + i * join.across_y;
                return sky.at(x, y);
            };
            auto difference = [&](int k, int i, int j) {
                int sum = 0;
                for (int c = 0; c < 3; ++c) sum += std::abs(int(value(k, i)[c]) - int(value(k, j)[c]));
                return sum / 3.0;
            };
            for (int k = 0; k < f; ++k) {
                across += difference(k, 0, 1);
                inside += (difference(k, -1, 0) + difference(k, 1, 2)) / 2;
            }
        }
        EXPECT_LE(across, 1.75 * inside + 1) << join.name << ": across " << across << ", inside " << inside;
    }
}

}  // namespace
}  // namespace bolyai
