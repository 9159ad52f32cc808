#include "render/lane_math.h"

#include <algorithm>
#include <cmath>

namespace bolyai {

void highlight_lobes(const float* __restrict r_dot_v, const float* __restrict exponent, float* __restrict lobe) {
    for (int k = 0; k < kMathLanes; ++k) lobe[k] = std::pow(r_dot_v[k] > 0 ? r_dot_v[k] : 0.0f, exponent[k]);
}

void mip_levels(const float* __restrict texels, float* __restrict level) {
    // The floor keeps log2 finite, far below any level a texture has.
    for (int k = 0; k < kMathLanes; ++k) level[k] = std::log2(std::max(texels[k], 1e-8f));
}

}  // namespace bolyai
