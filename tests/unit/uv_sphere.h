// A UV sphere of radius 1 about the origin as modellers write it, as OBJ text: rings x segments
// quads, six decimals (-0.000000 at a pole), no normals; the poles' rings of quads have two
// corners at the pole, so half their triangles have zero area.
#pragma once

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>

namespace bolyai {

inline std::string uv_sphere_obj(int rings, int segments) {
    std::ostringstream obj;
    obj << std::fixed << std::setprecision(6);
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const double theta = std::numbers::pi * r / rings, phi = 2 * std::numbers::pi * s / segments;
            obj << "v " << std::sin(theta) * std::cos(phi) << ' ' << std::cos(theta) << ' ' << -std::sin(theta) * std::sin(phi)
                << '\n';
        }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const int a = r * segments + s + 1, b = r * segments + (s + 1) % segments + 1;
            obj << "f " << a << ' ' << a + segments << ' ' << b + segments << ' ' << b << '\n';
        }
    return obj.str();
}

}  // namespace bolyai
