// Trilinear texture sampling against values worked out by hand from the texels.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "image/colour.h"
#include "render/sky.h"
#include "render/texture.h"

namespace bolyai {
namespace {

// A 4x2 image whose texels are all different: sRGB (40 x + 10, 100 y + 20, 7 (x + 4 y)).
Image8 gradient() {
    Image8 image(4, 2, 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(40 * x + 10), p[1] = std::uint8_t(100 * y + 20), p[2] = std::uint8_t(7 * (x + 4 * y));
        }
    return image;
}

glm::vec3 decoded(const Image8& image, int x, int y) {
    const std::uint8_t* p = image.at(x, y);
    return {srgb_to_linear(p[0] / 255.0f), srgb_to_linear(p[1] / 255.0f), srgb_to_linear(p[2] / 255.0f)};
}

void expect_near(glm::vec3 actual, glm::vec3 expected, float tolerance) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// One texture in a set of its own, sampled a point at a time.
struct Texture {
    explicit Texture(const Image8& image) : index(set.add(image)) {}
    glm::vec3 sample(glm::vec2 uv, float lod) const { return set.sample(index, uv, lod); }
    TextureSet set;
    int index;
};

// Texels keep the root of linear light to the nearest 1/1023: linear light within twice the
// root's half step (the derivative of the square is at most 2).
constexpr float kQuantum = 2 * 0.5f / 1023 + 1e-7f;

TEST(Texture, TexelCentresOfTheFinestLevelAreTheImageDecoded) {
    Image8 image = gradient();
    Texture texture(image);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            SCOPED_TRACE(testing::Message() << x << "," << y);
            expect_near(texture.sample({(x + 0.5f) / 4, (y + 0.5f) / 2}, 0), decoded(image, x, y), kQuantum);
        }
}

TEST(Texture, EveryLevelOfAn8BitImageStaysApart) {
    // All 256 greys in a row: their texels decode in strictly increasing order, each near its level.
    Image8 image(256, 1, 3);
    for (int x = 0; x < 256; ++x) std::fill_n(image.at(x, 0), 3, std::uint8_t(x));
    Texture texture(image);
    float previous = -1;
    for (int x = 0; x < 256; ++x) {
        SCOPED_TRACE(testing::Message() << "grey " << x);
        glm::vec3 grey = texture.sample({(x + 0.5f) / 256, 0.5f}, 0);
        expect_near(grey, decoded(image, x, 0), kQuantum);
        EXPECT_GT(grey.x, previous);
        previous = grey.x;
    }
}

TEST(Texture, BilinearBetweenTexelsAndAcrossTheWrappedEdge) {
    Image8 image = gradient();
    Texture texture(image);
    // Halfway between texels (1, 0) and (2, 0), and a quarter of the way from row 0 to row 1.
    glm::vec3 row0 = (decoded(image, 1, 0) + decoded(image, 2, 0)) * 0.5f;
    glm::vec3 row1 = (decoded(image, 1, 1) + decoded(image, 2, 1)) * 0.5f;
    expect_near(texture.sample({0.5f, 0.25f + 0.25f * 0.5f}, 0), row0 * 0.75f + row1 * 0.25f, 2 * kQuantum);
    // u = 0 lies halfway between the last column and the first: the texture repeats.
    expect_near(texture.sample({0.0f, 0.25f}, 0), (decoded(image, 3, 0) + decoded(image, 0, 0)) * 0.5f, 2 * kQuantum);
    expect_near(texture.sample({3.0f, 0.25f}, 0), texture.sample({0.0f, 0.25f}, 0), 2 * kQuantum);
    // And from the other side: a quarter of the way from the last column's centre to the first's.
    expect_near(texture.sample({3.75f / 4, 0.25f}, 0), decoded(image, 3, 0) * 0.75f + decoded(image, 0, 0) * 0.25f,
                2 * kQuantum);
    expect_near(texture.sample({-0.875f, 1.25f}, 0), decoded(image, 0, 0), 2 * kQuantum);
}

TEST(Texture, CoarseLevelsAverageInLinearLight) {
    // Black and white in a checker: every coarser level is the linear average, 0.5 (sRGB 188),
    // not the sRGB average 127.5 (0.21 in linear light).
    Image8 checker(2, 2, 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) std::fill_n(checker.at(x, y), 3, std::uint8_t((x + y) % 2 ? 255 : 0));
    Texture texture(checker);
    expect_near(texture.sample({0.3f, 0.6f}, 1), glm::vec3(0.5f), kQuantum);
    expect_near(texture.sample({0.3f, 0.6f}, 7), glm::vec3(0.5f), kQuantum);  // beyond the coarsest: the coarsest
    // Between the levels, blended linearly: at a texel centre of level 0 (black), a quarter of the way up.
    expect_near(texture.sample({0.25f, 0.25f}, 0.25f), glm::vec3(0.25f * 0.5f), kQuantum);
}

TEST(Texture, SixteenLanesSampleTheirOwnTexturesAndLanesWithoutOneKeepTheirColour) {
    // Three textures of different sizes in one set, each lane with its own texture, place and level.
    Image8 noise(16, 8, 3);
    for (std::size_t i = 0; i < noise.pixels.size(); ++i) noise.pixels[i] = std::uint8_t(i * 37 % 251);
    const Image8 images[3] = {gradient(), noise, Image8(1, 1, 3)};
    TextureSet set;
    std::vector<Texture> alone;
    for (const Image8& image : images) {
        set.add(image);
        alone.emplace_back(image);
    }
    constexpr int n = kLanes;
    alignas(64) int texture[n];
    alignas(64) float u[n], v[n], lod[n], red[n], green[n], blue[n];
    for (int k = 0; k < n; ++k) {
        texture[k] = k % 4 == 3 ? -1 : k % 4;
        u[k] = 0.37f * float(k) - 2, v[k] = 1.3f - 0.21f * float(k), lod[k] = 0.3f * float(k) - 1;
        red[k] = green[k] = blue[k] = float(k);
    }
    set.sample(texture, u, v, lod, red, green, blue);
    for (int k = 0; k < n; ++k) {
        SCOPED_TRACE(testing::Message() << "lane " << k);
        glm::vec3 expected = texture[k] < 0 ? glm::vec3(float(k)) : alone[texture[k]].sample({u[k], v[k]}, lod[k]);
        EXPECT_EQ(glm::vec3(red[k], green[k], blue[k]), expected);
    }
}

TEST(Texture, NonFiniteCoordinatesSampleInsideTheTexture) {
    // A broken mesh or camera must not read outside the texels: the sample is some texel's colour.
    Texture texture(gradient());
    const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                         -std::numeric_limits<float>::infinity(), 1e30f, -1e30f};
    for (float x : bad) {
        SCOPED_TRACE(testing::Message() << x);
        for (glm::vec3 colour : {texture.sample({x, 0.5f}, 0), texture.sample({0.5f, x}, 0), texture.sample({0.5f, 0.5f}, x)}) {
            EXPECT_GE(std::min({colour.x, colour.y, colour.z}), 0.0f);
            EXPECT_LE(std::max({colour.x, colour.y, colour.z}), 1.0f);
        }
    }
}

TEST(Sky, EachDirectionSeesItsFaceOfTheCrossAndNoneBleedsIntoAnother) {
    // A 4x3 cross of 8x8 faces, each one grey level, the cells outside the cross white.
    const int n = 8;
    const int cell[6][2] = {{0, 1}, {1, 1}, {2, 1}, {3, 1}, {1, 0}, {1, 2}};  // left, front, right, back, top, bottom
    Sky sky;
    sky.kind = SkyKind::CubeCross;
    sky.cube_cross = Image8(4 * n, 3 * n, 3);
    std::fill(sky.cube_cross.pixels.begin(), sky.cube_cross.pixels.end(), std::uint8_t(255));
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) std::fill_n(sky.cube_cross.at(cell[f][0] * n + x, cell[f][1] * n + y), 3, std::uint8_t(30 * f));
    SkyMap map(sky);
    auto grey = [](int f) { return glm::vec3(srgb_to_linear(30.0f * float(f) / 255.0f)); };
    const glm::vec3 directions[6] = {{-1, 0, 0}, {0, 0, -1}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, -1, 0}};
    for (int f = 0; f < 6; ++f) {
        SCOPED_TRACE(testing::Message() << "face " << f);
        expect_near(map.lookup(directions[f]), grey(f), kQuantum);
        // Towards a corner of the face, where bilinear reaches past its last texel: still its own.
        glm::vec3 slanted = directions[f] * 1.0f + glm::vec3(0.999f) * (glm::vec3(1) - glm::abs(directions[f]));
        expect_near(map.lookup(glm::normalize(slanted)), grey(f), kQuantum);
    }
}

TEST(Sky, SixteenDirectionsAtOnceSeeWhatEachSeesAlone) {
    // A cross whose texels all differ, looked up in sixteen directions over every face, the
    // zero vector among them.
    const int n = 8;
    Sky sky;
    sky.kind = SkyKind::CubeCross;
    sky.cube_cross = Image8(4 * n, 3 * n, 3);
    for (std::size_t i = 0; i < sky.cube_cross.pixels.size(); ++i) sky.cube_cross.pixels[i] = std::uint8_t(i * 29 % 253);
    SkyMap map(sky);
    constexpr int lanes = kLanes;
    alignas(64) float dx[lanes], dy[lanes], dz[lanes], red[lanes], green[lanes], blue[lanes];
    for (int k = 0; k < lanes; ++k) {
        const float angle = 0.7f * float(k);
        dx[k] = std::cos(angle) * float(k % 5 - 2), dy[k] = float(k % 3) - 1, dz[k] = std::sin(angle);
    }
    dx[7] = dy[7] = dz[7] = 0;
    map.lookup(dx, dy, dz, red, green, blue);
    for (int k = 0; k < lanes; ++k) {
        SCOPED_TRACE(testing::Message() << "lane " << k);
        EXPECT_EQ(glm::vec3(red[k], green[k], blue[k]), map.lookup(glm::vec3(dx[k], dy[k], dz[k])));
    }
}

}  // namespace
}  // namespace bolyai
