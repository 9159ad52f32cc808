#include "image/procedural.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "util/thread_pool.h"

namespace bolyai {
namespace {

// ---------------------------------------------------------------------------------------------
// Randomness. Everything random is a pure function of the seed and integer lattice coordinates,
// so an image is reproducible, and a lattice indexed modulo its period repeats exactly.

// Chris Wellons' "lowbias32" finaliser: full avalanche in two multiplies, and a bijection, so
// chaining it never merges distinct inputs.
constexpr std::uint32_t mix32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

// The golden-ratio offset keeps seed 0 off mix32's fixed point mix32(0) == 0.
constexpr std::uint32_t kSeedOffset = 0x9e3779b9U;

// Hashes a seed and lattice coordinates one at a time, so loops over a lattice can hash the
// outer coordinates once.
constexpr std::uint32_t hash_start(std::uint32_t seed) { return mix32(seed + kSeedOffset); }
constexpr std::uint32_t hash_step(std::uint32_t h, std::int32_t coordinate) { return mix32(h ^ std::uint32_t(coordinate)); }
constexpr std::uint32_t hash(std::uint32_t seed, std::int32_t a, std::int32_t b = 0, std::int32_t c = 0) {
    return hash_step(hash_step(hash_step(hash_start(seed), a), b), c);
}

// Independent random streams from one seed, one per pattern layer, so that e.g. the tile
// colours do not repeat the shape of the glaze noise.
enum class Stream : std::uint32_t {
    TileColour = 1, TileGlaze, Grout,
    BrickColour, BrickMottle, BrickGrain, BrickEdge, Mortar,
    RockWarpU, RockWarpV, RockBase, RockCrags, RockTint, RockCrack, RockCrackMask,
    WallPlaster, WallGrain,
    Stars, Nebula,
};

std::uint32_t stream(std::uint32_t seed, Stream s) { return mix32(seed ^ mix32(std::uint32_t(s))); }

// Uniform in [0,1) from well-mixed bits; 24 bits are all a float holds exactly.
float to_unit(std::uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }
// The k-th uniform number in [0,1) drawn from hash h.
float unit(std::uint32_t h, std::uint32_t k = 0) { return to_unit(mix32(h + k)); }
float signed_unit(std::uint32_t h, std::uint32_t k = 0) { return 2 * unit(h, k) - 1; }

// ---------------------------------------------------------------------------------------------
// Small maths.

float lerp(float a, float b, float t) { return a + (b - a) * t; }
float clamp01(float x) { return std::clamp(x, 0.0f, 1.0f); }
float smoothstep(float edge0, float edge1, float x) {
    float t = clamp01((x - edge0) / (edge1 - edge0));
    return t * t * (3 - 2 * t);
}
// Perlin's quintic: zero first and second derivatives at lattice points, so noise shows no
// creases along lattice lines.
float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
int wrap(int i, int period) {
    int r = i % period;
    return r < 0 ? r + period : r;
}

struct Rgb {
    float r, g, b;
};
Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
Rgb operator*(Rgb a, Rgb b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
Rgb operator*(Rgb a, float s) { return {a.r * s, a.g * s, a.b * s}; }
Rgb mix(Rgb a, Rgb b, float t) { return {lerp(a.r, b.r, t), lerp(a.g, b.g, t), lerp(a.b, b.b, t)}; }

struct Vec3 {
    float x, y, z;
};
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
float length(Vec3 a) { return std::sqrt(dot(a, a)); }

// ---------------------------------------------------------------------------------------------
// Noise.

// Eight unit gradients at equal angles: enough directions that the lattice does not show.
constexpr float kDiagonal = 0.70710678f;
constexpr std::array<std::array<float, 2>, 8> kGradients = {{
    {1, 0}, {kDiagonal, kDiagonal}, {0, 1}, {-kDiagonal, kDiagonal},
    {-1, 0}, {-kDiagonal, -kDiagonal}, {0, -1}, {kDiagonal, -kDiagonal},
}};

// Perlin gradient noise in lattice units whose lattice repeats every `period` cells in x and
// y. Roughly in [-1,1].
float periodic_noise(float x, float y, int period, std::uint32_t seed) {
    float x0 = std::floor(x), y0 = std::floor(y);
    int ix = int(x0), iy = int(y0);
    float tx = x - x0, ty = y - y0;
    auto corner = [&](int dx, int dy) {
        const auto& g = kGradients[hash(seed, wrap(ix + dx, period), wrap(iy + dy, period)) & 7];
        return g[0] * (tx - dx) + g[1] * (ty - dy);
    };
    float sx = fade(tx), sy = fade(ty);
    float n = lerp(lerp(corner(0, 0), corner(1, 0), sx), lerp(corner(0, 1), corner(1, 1), sx), sy);
    // With unit gradients 2D Perlin noise peaks at sqrt(2)/2.
    return n * 1.41421356f;
}

// Fractal sum over texture coordinates (u, v) in [0,1): the first octave has `period` lattice
// cells across the texture and each further octave twice as many, so every octave, and the
// sum, wraps at the texture's edges. Normalised by the total amplitude, so roughly [-1,1],
// though mostly within +-0.5.
float fbm(float u, float v, int period, int octaves, std::uint32_t seed, float gain = 0.5f) {
    float sum = 0, amplitude = 1, total = 0;
    for (int i = 0; i < octaves; ++i, period *= 2, amplitude *= gain) {
        sum += amplitude * periodic_noise(u * period, v * period, period, mix32(seed + std::uint32_t(i)));
        total += amplitude;
    }
    return sum / total;
}

// Like fbm but summing |noise|: creases where each octave crosses zero, as in rough stone.
// Roughly [0,1], mostly about 0.35.
float turbulence(float u, float v, int period, int octaves, std::uint32_t seed) {
    float sum = 0, amplitude = 1, total = 0;
    for (int i = 0; i < octaves; ++i, period *= 2, amplitude *= 0.5f) {
        sum += amplitude * std::abs(periodic_noise(u * period, v * period, period, mix32(seed + std::uint32_t(i))));
        total += amplitude;
    }
    return sum / total;
}

// Value noise in 3D, not periodic: the sky evaluates it on directions, which need no wrap. A
// lattice keeps the values at the corners of the cell it was last asked in: the texels of a
// row of the sky mostly fall in the cell of the one before, and hashing its corners again for
// each was a third of the sky's time.
class ValueNoise {
public:
    explicit ValueNoise(std::uint32_t seed) : start_(hash_start(seed)) {}

    float operator()(Vec3 p) {
        float x0 = std::floor(p.x), y0 = std::floor(p.y), z0 = std::floor(p.z);
        int ix = int(x0), iy = int(y0), iz = int(z0);
        if (!filled_ || ix != ix_ || iy != iy_ || iz != iz_) fill(ix, iy, iz);
        float sx = fade(p.x - x0), sy = fade(p.y - y0), sz = fade(p.z - z0);
        auto edge = [&](int x, int y) { return lerp(corner_[x][y][0], corner_[x][y][1], sz); };  // along z
        auto face = [&](int x) { return lerp(edge(x, 0), edge(x, 1), sy); };                      // across y
        return lerp(face(0), face(1), sx);
    }

private:
    void fill(int ix, int iy, int iz) {
        for (int x = 0; x < 2; ++x) {
            const std::uint32_t hx = hash_step(start_, ix + x);
            for (int y = 0; y < 2; ++y) {
                const std::uint32_t hxy = hash_step(hx, iy + y);
                for (int z = 0; z < 2; ++z) corner_[x][y][z] = 2 * to_unit(hash_step(hxy, iz + z)) - 1;
            }
        }
        ix_ = ix, iy_ = iy, iz_ = iz, filled_ = true;
    }

    std::uint32_t start_;
    bool filled_ = false;
    int ix_ = 0, iy_ = 0, iz_ = 0;
    float corner_[2][2][2];
};

// Fractal sum of octaves of value noise, each of its own seed and the lattice of the one
// before scaled by 2.03; the octaves' cells kept from call to call.
class Fbm3 {
public:
    Fbm3(std::uint32_t seed, int octaves) {
        for (int i = 0; i < octaves; ++i) octaves_.emplace_back(mix32(seed + std::uint32_t(i)));
    }

    float operator()(Vec3 p) {
        float sum = 0, amplitude = 1, total = 0;
        for (ValueNoise& octave : octaves_) {
            sum += amplitude * octave(p);
            total += amplitude;
            amplitude *= 0.5f;
            // A non-integer lacunarity keeps the octaves' lattices from lining up.
            p = p * 2.03f;
        }
        return sum / total;
    }

private:
    std::vector<ValueNoise> octaves_;
};

// ---------------------------------------------------------------------------------------------
// Textures. Colours are authored as they should display (sRGB-encoded) and stored as is.

std::uint8_t to_byte(float c) { return std::uint8_t(std::lround(clamp01(c) * 255)); }

// Texture coordinate of texel i's centre.
float texel_centre(int i, int size) { return (i + 0.5f) / size; }

// Fills a size x size image with colour_at(x, y).
template <typename ColourAt>
Image8 paint(int size, ColourAt&& colour_at) {
    Image8 image(size, size, 3);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            Rgb c = colour_at(x, y);
            std::uint8_t* p = image.at(x, y);
            p[0] = to_byte(c.r);
            p[1] = to_byte(c.g);
            p[2] = to_byte(c.b);
        }
    }
    return image;
}

// How much of a pixel `pixel` wide lies beyond an edge `distance` from its centre, as a box
// filter sees it: anti-aliases the joints between tiles and bricks.
float coverage(float distance, float pixel) { return clamp01(distance / pixel + 0.5f); }

Rgb tiles(float u, float v, float pixel, std::uint32_t seed) {
    constexpr int kTiles = 4;                       // tiles along each side of the texture
    constexpr float kGroutHalfWidth = 0.02f;        // in tile widths: a 12 mm joint on 30 cm tiles
    constexpr float kBevelWidth = 0.035f;           // rounded tile edges, in tile widths
    constexpr float kBevelDarkening = 0.18f;        // a rounded edge faces away from overhead light
    constexpr float kShadeVariation = 0.05f;        // tiles from one batch differ a few percent
    constexpr float kTintVariation = 0.015f;
    constexpr Rgb kGlaze = {0.80f, 0.77f, 0.71f};   // pale warm-grey ceramic
    constexpr Rgb kGrout = {0.42f, 0.40f, 0.37f};

    float tu = u * kTiles, tv = v * kTiles;
    int column = int(std::floor(tu)), row = int(std::floor(tv));
    float fu = tu - column, fv = tv - row;
    float edge = std::min({fu, 1 - fu, fv, 1 - fv});  // to the nearest tile edge, in tile widths

    std::uint32_t h = hash(stream(seed, Stream::TileColour), wrap(column, kTiles), wrap(row, kTiles));
    float shade = 1 + kShadeVariation * signed_unit(h, 0);
    Rgb tint = {1 + kTintVariation * signed_unit(h, 1), 1 + kTintVariation * signed_unit(h, 2),
                1 + kTintVariation * signed_unit(h, 3)};
    // Glazes are nearly uniform: a faint cloudiness, two cells per tile at the coarsest.
    float glaze_noise = 1 + 0.05f * fbm(u, v, 2 * kTiles, 4, stream(seed, Stream::TileGlaze));
    float bevel = 1 - kBevelDarkening * (1 - smoothstep(kGroutHalfWidth, kGroutHalfWidth + kBevelWidth, edge));
    Rgb tile = kGlaze * tint * (shade * glaze_noise * bevel);

    // Grout is sandy: stronger, finer noise than the glaze.
    Rgb grout = kGrout * (1 + 0.15f * fbm(u, v, 16 * kTiles, 2, stream(seed, Stream::Grout)));
    return mix(grout, tile, coverage(edge - kGroutHalfWidth, pixel * kTiles));
}

Rgb bricks(float u, float v, float pixel, std::uint32_t seed) {
    // Even, so the half-brick offset of alternate courses lines up across the top/bottom wrap.
    constexpr int kCourses = 12;
    constexpr int kBricksPerCourse = 4;  // bricks 3 times as long as a course is high, like 215 x 65 mm
    constexpr float kCourseHeight = 1.0f / kCourses;
    constexpr float kBrickLength = 1.0f / kBricksPerCourse;
    constexpr float kMortarHalfWidth = 0.09f * kCourseHeight;  // a 10 mm joint in a 75 mm course
    constexpr float kEdgeRoughness = 0.25f * kMortarHalfWidth;  // chipped, uneven arrises
    constexpr Rgb kBrickRed = {0.58f, 0.27f, 0.18f};
    constexpr Rgb kBrickDark = {0.40f, 0.19f, 0.15f};   // over-fired, purplish bricks
    constexpr Rgb kBrickOrange = {0.68f, 0.38f, 0.22f};  // under-fired, paler bricks
    constexpr Rgb kMortar = {0.68f, 0.65f, 0.60f};

    float cv = v * kCourses;
    int course = int(std::floor(cv));
    float fv = cv - course;
    float offset = (wrap(course, 2) == 1) ? 0.5f : 0.0f;  // running bond: joints over brick centres
    float bu = u * kBricksPerCourse + offset;
    int column = int(std::floor(bu));
    float fu = bu - column;
    float edge = std::min(std::min(fu, 1 - fu) * kBrickLength, std::min(fv, 1 - fv) * kCourseHeight);
    edge += kEdgeRoughness * fbm(u, v, 48, 2, stream(seed, Stream::BrickEdge));

    std::uint32_t h = hash(stream(seed, Stream::BrickColour), wrap(column, kBricksPerCourse), wrap(course, kCourses));
    // Most bricks are the common red; a few lean dark or pale, as fired bricks do.
    float firing = signed_unit(h, 0);
    Rgb base = firing < 0 ? mix(kBrickRed, kBrickDark, firing * firing) : mix(kBrickRed, kBrickOrange, firing * firing);
    float shade = 1 + 0.08f * signed_unit(h, 1);
    float mottle = 1 + 0.10f * fbm(u, v, 16, 5, stream(seed, Stream::BrickMottle)) +
                   0.07f * fbm(u, v, 128, 2, stream(seed, Stream::BrickGrain));  // sand in the clay
    // Edges near the joint are a little darker: they sit back from the face and hold dirt.
    float arris = 1 - 0.15f * (1 - smoothstep(kMortarHalfWidth, 2.5f * kMortarHalfWidth, edge));
    Rgb brick = base * (shade * mottle * arris);

    Rgb mortar = kMortar * (1 + 0.12f * fbm(u, v, 64, 2, stream(seed, Stream::Mortar)));
    return mix(mortar, brick, coverage(edge - kMortarHalfWidth, pixel));
}

// Rock is a height field, coloured by height and lit by its own slope so the surface reads as
// rough relief rather than as a flat stain.
struct RockHeight {
    std::uint32_t seed;

    // Height, roughly [-1,1], and how much of it is crack, [0,1].
    std::pair<float, float> operator()(float u, float v) const {
        constexpr float kWarp = 0.06f;        // domain warp, in texture widths: bends the noise into strata
        constexpr float kCragginess = 0.5f;   // share of sharp-creased turbulence in the relief
        constexpr float kCrackDepth = 0.6f;
        // Offsetting (u, v) by periodic noise keeps the lookups periodic.
        float wu = u + kWarp * fbm(u, v, 3, 3, stream(seed, Stream::RockWarpU));
        float wv = v + kWarp * fbm(u, v, 3, 3, stream(seed, Stream::RockWarpV));
        float height = fbm(wu, wv, 4, 7, stream(seed, Stream::RockBase), 0.55f) +
                       kCragginess * (turbulence(wu, wv, 8, 5, stream(seed, Stream::RockCrags)) - 0.35f);
        // Cracks follow the zero set of a noise (where 1 - |n| ridges), thinned by a power and
        // gated by a second noise so they run out instead of forming a closed net.
        float n = fbm(wu, wv, 5, 3, stream(seed, Stream::RockCrack), 0.45f);
        float ridge = std::pow(1 - std::min(1.0f, std::abs(n) * 4), 6.0f);
        float gate = smoothstep(-0.1f, 0.25f, fbm(u, v, 3, 2, stream(seed, Stream::RockCrackMask)));
        float crack = ridge * gate;
        return {height - kCrackDepth * crack, crack};
    }
};

Image8 rock(int size, std::uint32_t seed) {
    constexpr Rgb kDark = {0.27f, 0.25f, 0.23f};
    constexpr Rgb kLight = {0.58f, 0.55f, 0.50f};
    constexpr Rgb kBrown = {0.56f, 0.45f, 0.34f};
    constexpr float kBrownShare = 0.45f;
    constexpr float kCrackDarkening = 0.5f;
    constexpr float kRelief = 0.012f;  // shading change per unit slope (height per texture width)

    RockHeight height_at{seed};
    std::vector<std::pair<float, float>> field(std::size_t(size) * size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) field[std::size_t(y) * size + x] = height_at(texel_centre(x, size), texel_centre(y, size));
    }
    // Neighbours wrap round, as the texture does, so the shading is seamless too.
    auto sample = [&](int x, int y) { return field[std::size_t(wrap(y, size)) * size + wrap(x, size)]; };

    return paint(size, [&](int x, int y) {
        auto [height, crack] = sample(x, y);
        // Lit from the top left, the usual convention for relief: the slope along the
        // diagonal, over the two diagonal neighbours, 2 sqrt(2) texels apart. A surface rising
        // towards the light faces away from it and darkens. The clamp keeps the steep walls of
        // cracks from burning out to black or white.
        float slope = (sample(x - 1, y - 1).first - sample(x + 1, y + 1).first) * size / (2 * 1.41421356f);
        float lighting = std::clamp(1 - kRelief * slope, 0.5f, 1.5f);

        float u = texel_centre(x, size), v = texel_centre(y, size);
        Rgb colour = mix(kDark, kLight, smoothstep(-0.5f, 0.5f, height));
        float tint = smoothstep(-0.2f, 0.4f, fbm(u, v, 3, 4, stream(seed, Stream::RockTint)));
        colour = mix(colour, colour * kBrown * (1 / kLight.g), kBrownShare * tint);
        return colour * (lighting * (1 - kCrackDarkening * crack));
    });
}

Rgb wall(float u, float v, std::uint32_t seed) {
    constexpr Rgb kPlaster = {0.86f, 0.81f, 0.71f};  // light beige
    // Low contrast: broad trowel-scale variation, then a fine sand grain.
    float broad = 0.04f * fbm(u, v, 4, 5, stream(seed, Stream::WallPlaster));
    float grain = 0.03f * fbm(u, v, 128, 2, stream(seed, Stream::WallGrain));
    return kPlaster * (1 + broad + grain);
}

Image8 checker(int size) {
    constexpr int kCells = 8;
    constexpr std::uint8_t kLight = 192, kDark = 96;  // as documented in the header
    Image8 image(size, size, 3);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            // Integer cell bounds, so the values are exact and the 8 cells tile any size.
            int cell_x = x * kCells / size, cell_y = y * kCells / size;
            std::uint8_t value = (cell_x + cell_y) % 2 == 0 ? kLight : kDark;
            std::fill_n(image.at(x, y), 3, value);
        }
    }
    return image;
}

// ---------------------------------------------------------------------------------------------
// Sky.

float srgb_encode(float linear) {
    linear = clamp01(linear);
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1 / 2.4f) - 0.055f;
}

// Stars are points on the unit sphere, at most one per cell of a 3D grid, jittered within the
// cell and projected onto the sphere. Only cells whose jittered point lies within half a cell
// of the sphere keep their star: the projection then moves it less than half a cell, so a
// direction within half a cell of a star is within one cell of its grid point in every axis,
// and the 27 cells around a direction hold every star that can light it. Because the star
// field is a function of direction alone, cube faces join without seams. The shell has
// constant thickness, so stars are uniform over the sphere.
struct StarField {
    std::uint32_t seed;
    float cell;   // grid spacing, in units of the sphere's radius
    float texel;  // angle one texel spans at a face's centre
};

// Star counts grow about threefold per magnitude while brightness falls by 10^0.4 per
// magnitude, as in the real sky: many faint stars, a few bright ones.
constexpr float kStarMagnitudes = 6;
constexpr float kCountGrowth = 3;
constexpr float kBrightestStar = 3.0f;  // linear peak; bright stars saturate into a small disc
constexpr float kStarProbability = 0.7f;
// Gaussian width of the faintest star and the extra width of the brightest, in texels; beyond
// kStarReach texels (5 sigma) even the brightest star has faded below one 8-bit step.
constexpr float kStarWidth = 0.55f;
constexpr float kStarBloom = 0.6f;
constexpr float kStarReach = 5 * (kStarWidth + kStarBloom);

Rgb star_colour(float temperature) {
    // Blue-white to orange, weighted towards white as most visible stars look.
    constexpr std::array<Rgb, 4> kPalette = {{{0.70f, 0.80f, 1.00f}, {1.0f, 1.0f, 1.0f}, {1.0f, 0.90f, 0.72f}, {1.0f, 0.70f, 0.50f}}};
    float t = temperature * temperature * 3;  // squared: the hot end of the palette dominates
    int i = std::min(int(t), 2);
    return mix(kPalette[i], kPalette[i + 1], t - i);
}

// The stars that can light a direction, by the grid cell it falls in: the stars of the 27
// cells around that cell, in the order star_light sums them. Hashing those cells again for
// every texel was most of the sky's time.
struct Star {
    Vec3 p;  // in its cell, off the unit sphere
    float inverse_radius;
    std::uint32_t h;  // its cell's hash, which gives the star's other properties
};

class StarNeighbourhoods {
public:
    explicit StarNeighbourhoods(const StarField& field) : cell_(field.cell) {
        // Directions are unit vectors, so their cells lie within these, with a cell either side
        // for the neighbours and one for rounding.
        first_ = int(std::floor(-1 / field.cell)) - 2;
        side_ = int(std::floor(1 / field.cell)) + 2 - first_ + 1;
        std::vector<int> star_of(std::size_t(side_) * side_ * side_, -1);
        const std::uint32_t h0 = hash_start(field.seed);
        for (int ix = first_; ix < first_ + side_; ++ix) {
            const std::uint32_t hx = hash_step(h0, ix);
            for (int iy = first_; iy < first_ + side_; ++iy) {
                const std::uint32_t hxy = hash_step(hx, iy);
                for (int iz = first_; iz < first_ + side_; ++iz) {
                    const std::uint32_t h = hash_step(hxy, iz);
                    if (to_unit(h) >= kStarProbability) continue;
                    Vec3 p = {(ix + unit(h, 1)) * field.cell, (iy + unit(h, 2)) * field.cell, (iz + unit(h, 3)) * field.cell};
                    float radius = length(p);
                    if (std::abs(radius - 1) >= 0.5f * field.cell) continue;
                    star_of[index(ix, iy, iz)] = int(stars_.size());
                    stars_.push_back({p, 1 / radius, h});
                }
            }
        }
        // Lists for the cells within a cell of the sphere, which every unit direction's is
        // (whatever the rounding of the direction and of its division by the cell); the
        // others are never asked for and stay empty.
        first_listed_.reserve(star_of.size() + 1);
        for (int ix = first_; ix < first_ + side_; ++ix)
            for (int iy = first_; iy < first_ + side_; ++iy)
                for (int iz = first_; iz < first_ + side_; ++iz) {
                    first_listed_.push_back(std::uint32_t(listed_.size()));
                    if (!near_sphere(ix, iy, iz)) continue;
                    for (int jx = ix - 1; jx <= ix + 1; ++jx)
                        for (int jy = iy - 1; jy <= iy + 1; ++jy)
                            for (int jz = iz - 1; jz <= iz + 1; ++jz)
                                if (const int star = star_of[index(jx, jy, jz)]; star >= 0) listed_.push_back(std::uint32_t(star));
                }
        first_listed_.push_back(std::uint32_t(listed_.size()));
    }

    // Calls light(star) for each star that can light direction d, in star_light's order.
    template <class Light>
    void for_each_near(Vec3 d, Light&& light) const {
        const std::size_t at = index(int(std::floor(d.x / cell_)), int(std::floor(d.y / cell_)), int(std::floor(d.z / cell_)));
        for (std::uint32_t i = first_listed_[at]; i < first_listed_[at + 1]; ++i) light(stars_[listed_[i]]);
    }

private:
    std::size_t index(int ix, int iy, int iz) const {
        return (std::size_t(ix - first_) * side_ + std::size_t(iy - first_)) * side_ + std::size_t(iz - first_);
    }
    // Whether the cell lies within a cell of the unit sphere, and is not on the table's edge.
    bool near_sphere(int ix, int iy, int iz) const {
        if (std::min({ix, iy, iz}) == first_ || std::max({ix, iy, iz}) == first_ + side_ - 1) return false;
        double nearest = 0, farthest = 0;
        for (int i : {ix, iy, iz}) {
            const double low = double(i) * cell_, high = double(i + 1) * cell_;
            const double near = low > 0 ? low : high < 0 ? high : 0;
            nearest += near * near;
            farthest += std::max(low * low, high * high);
        }
        return std::sqrt(nearest) <= 1 + cell_ && std::sqrt(farthest) >= 1 - cell_;
    }

    float cell_;
    int first_, side_;
    std::vector<Star> stars_;
    std::vector<std::uint32_t> first_listed_;  // per cell, its list in listed_; one more at the end
    std::vector<std::uint32_t> listed_;        // indices into stars_
};

Rgb star_light(Vec3 d, const StarField& field, const StarNeighbourhoods& stars) {
    Rgb sum = {0, 0, 0};
    stars.for_each_near(d, [&](const Star& star) {
        Vec3 offset = d - star.p * star.inverse_radius;  // chord, which equals the angle at these scales
        float distance2 = dot(offset, offset);
        if (distance2 > kStarReach * kStarReach * field.texel * field.texel) return;  // most stars: skip the maths
        // Magnitude m in [0, M] (0 brightest) by inverting its distribution's CDF,
        // (g^m - 1) / (g^M - 1).
        float m = std::log(1 + unit(star.h, 4) * (std::pow(kCountGrowth, kStarMagnitudes) - 1)) / std::log(kCountGrowth);
        float brightness = kBrightestStar * std::pow(10.0f, -0.4f * m);
        float prominence = 1 - m / kStarMagnitudes;  // 1 for the brightest
        // About a texel wide, so each star shows as a dot at any resolution; brighter ones
        // bloom a little wider.
        float sigma = field.texel * (kStarWidth + kStarBloom * prominence * prominence);
        float falloff = std::exp(-distance2 / (2 * sigma * sigma));
        sum = sum + star_colour(unit(star.h, 5)) * (brightness * falloff);
    });
    return sum;
}

// The sky behind the stars, asked along a row of texels (its clouds' noise keeps its cells from
// one texel to the next).
class SkyBackground {
public:
    explicit SkyBackground(std::uint32_t seed) : nebula_(stream(seed, Stream::Nebula), 6) {}
    Rgb operator()(Vec3 d);

private:
    Fbm3 nebula_;
};

Rgb SkyBackground::operator()(Vec3 d) {
    constexpr Rgb kZenith = {0.0006f, 0.0008f, 0.0025f};   // linear: a near-black navy
    constexpr Rgb kHorizon = {0.010f, 0.008f, 0.028f};     // faint blue-violet airglow
    constexpr Rgb kNebula = {0.024f, 0.012f, 0.050f};      // blue-violet clouds
    constexpr float kGlowHeight = 0.22f;    // elevation (as sine) where the horizon glow falls to 1/e
    constexpr float kNebulaBand = 0.40f;    // the nebula keeps to a wider band round the horizon
    constexpr float kNebulaScale = 2.5f;    // lattice cells per radius: a few big clouds

    // Gaussian in elevation: smooth through the horizon, where exp(-|y|) would leave a crease.
    auto band = [&](float height) { return std::exp(-(d.y * d.y) / (height * height)); };
    Rgb colour = mix(kZenith, kHorizon, band(kGlowHeight));
    float clouds = smoothstep(0.05f, 0.55f, nebula_(d * kNebulaScale));
    return colour + kNebula * (clouds * clouds * band(kNebulaBand));
}

}  // namespace

Expected<ProceduralTexture> parse_procedural_texture(std::string_view name) {
    constexpr std::array<std::pair<std::string_view, ProceduralTexture>, 5> kNames = {{
        {"tiles", ProceduralTexture::Tiles},
        {"bricks", ProceduralTexture::Bricks},
        {"rock", ProceduralTexture::Rock},
        {"wall", ProceduralTexture::Wall},
        {"checker", ProceduralTexture::Checker},
    }};
    std::string choices;
    for (const auto& [text, kind] : kNames) {
        if (name == text) return kind;
        choices += (choices.empty() ? "'" : ", '") + std::string(text) + "'";
    }
    return Error{"expected one of " + choices + ", got '" + std::string(name) + "'"};
}

Image8 generate_texture(ProceduralTexture kind, int size, std::uint32_t seed) {
    if (size <= 0) return {};
    float pixel = 1.0f / size;
    // Patterns that are a function of position alone, evaluated at texel centres.
    auto pattern = [&](auto&& colour_at) {
        return paint(size, [&](int x, int y) { return colour_at(texel_centre(x, size), texel_centre(y, size)); });
    };
    switch (kind) {
    case ProceduralTexture::Tiles: return pattern([&](float u, float v) { return tiles(u, v, pixel, seed); });
    case ProceduralTexture::Bricks: return pattern([&](float u, float v) { return bricks(u, v, pixel, seed); });
    case ProceduralTexture::Rock: return rock(size, seed);
    case ProceduralTexture::Wall: return pattern([&](float u, float v) { return wall(u, v, seed); });
    case ProceduralTexture::Checker: return checker(size);
    }
    return {};
}

void cube_cross_direction(int face_index, float u, float v, float dir[3]) {
    using namespace cube_face;
    float a = 2 * u - 1, b = 2 * v - 1;  // across and down the face, each in [-1,1]
    float x, y, z;
    switch (face_index) {
    case kLeft: x = -1, y = -b, z = -a; break;
    case kRight: x = 1, y = -b, z = a; break;
    case kBack: x = -a, y = -b, z = 1; break;
    case kTop: x = a, y = 1, z = -b; break;
    case kBottom: x = a, y = -1, z = b; break;
    default: x = a, y = -b, z = -1; break;  // front
    }
    dir[0] = x, dir[1] = y, dir[2] = z;
}


Image8 generate_star_sky(int face_size, std::uint32_t seed) {
    if (face_size <= 0) return {};
    // Grid cells of 0.04 radius give some 5500 stars over the sphere, like the naked-eye sky.
    // Below about 575 texels a face's cells grow so a star's reach stays within the half cell
    // the search covers, at the cost of fewer stars (some 4400 at 512).
    constexpr float kCell = 0.04f;
    constexpr float kMinCellTexels = 2 * kStarReach;
    float texel = 2.0f / face_size;
    StarField field{stream(seed, Stream::Stars), std::max(kCell, kMinCellTexels * texel), texel};

    const StarNeighbourhoods stars(field);
    Image8 image(4 * face_size, 3 * face_size, 3);  // zero-filled, so unused cells are black
    // A scene's load waits for its sky: spread the rows of all faces over the pool.
    ThreadPool::shared().parallel_for(std::size_t(cube_face::kCount) * face_size, [&](std::size_t row, unsigned) {
        int face = int(row / face_size), j = int(row % face_size);
        const CubeCrossCell& cell = kCubeCrossCells[face];
        SkyBackground background(seed);
        for (int i = 0; i < face_size; ++i) {
            float dir[3];
            cube_cross_direction(face, (i + 0.5f) / face_size, (j + 0.5f) / face_size, dir);
            Vec3 d = {dir[0], dir[1], dir[2]};
            d = d * (1 / length(d));
            Rgb c = background(d) + star_light(d, field, stars);
            std::uint8_t* p = image.at(cell.column * face_size + i, cell.row * face_size + j);
            p[0] = to_byte(srgb_encode(c.r));
            p[1] = to_byte(srgb_encode(c.g));
            p[2] = to_byte(srgb_encode(c.b));
        }
    });
    return image;
}

std::shared_ptr<const Image8> shared_star_sky(int face_size, std::uint32_t seed) {
    struct Kept {
        int face_size;
        std::uint32_t seed;
        std::shared_ptr<const Image8> image;
    };
    // A handful: a server that loads scenes of many skies keeps the latest, not every one.
    constexpr std::size_t kKept = 4;
    static std::mutex mutex;
    static std::vector<Kept> kept;  // the most recently asked for last
    std::lock_guard lock(mutex);
    auto found = std::find_if(kept.begin(), kept.end(), [&](const Kept& k) { return k.face_size == face_size && k.seed == seed; });
    if (found == kept.end()) {
        if (kept.size() == kKept) kept.erase(kept.begin());
        kept.push_back({face_size, seed, std::make_shared<const Image8>(generate_star_sky(face_size, seed))});
    } else {
        std::rotate(found, found + 1, kept.end());
    }
    return kept.back().image;
}

}  // namespace bolyai
