#include "render/highlight.h"

#include <cmath>

namespace bolyai {

void highlight_lobes(const float* __restrict r_dot_v, const float* __restrict exponent, float* __restrict lobe) {
    for (int k = 0; k < kHighlightLanes; ++k) lobe[k] = std::pow(r_dot_v[k] > 0 ? r_dot_v[k] : 0.0f, exponent[k]);
}

}  // namespace bolyai
