#include "render/shading_normals.h"

namespace bolyai {

void interpolate_normals(const glm::vec3* vertex_normals, const glm::uvec3& triangle, const float* __restrict u,
                         const float* __restrict v, float* __restrict nx, float* __restrict ny, float* __restrict nz) {
    const glm::vec3 n0 = vertex_normals[triangle.x], n1 = vertex_normals[triangle.y], n2 = vertex_normals[triangle.z];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        const float w = 1 - u[k] - v[k];
        float x = w * n0.x + u[k] * n1.x + v[k] * n2.x;
        float y = w * n0.y + u[k] * n1.y + v[k] * n2.y;
        float z = w * n0.z + u[k] * n1.z + v[k] * n2.z;
        const float length = std::sqrt(x * x + y * y + z * z);
        const bool usable = length > 0;
        const float scale = (x * nx[k] + y * ny[k] + z * nz[k] < 0 ? -1.0f : 1.0f) / (usable ? length : 1.0f);
        nx[k] = usable ? x * scale : nx[k], ny[k] = usable ? y * scale : ny[k], nz[k] = usable ? z * scale : nz[k];
    }
}

}  // namespace bolyai
