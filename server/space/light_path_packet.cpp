// LightPathPacket (space/ray_path.h): sixteen light paths stepped together.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "scene/mesh.h"
#include "space/laws.h"
#include "space/ray_offset.h"
#include "space/ray_path.h"
#include "util/lane_select.h"

namespace bolyai {

namespace {

// What LightPathPacket::advance does with a lane, by what its segment met.
enum PacketStep : std::uint8_t {
    kInactive, kEndInSky, kEndOnSolid, kEndOnAvatar, kEndExhausted, kCrossBoundary, kCrossPortal, kHandOver
};

// The region all of a portal's exit lies in: -1 where its mapped triangles' bounds meet no warped
// region's bounds (warped_region_at then finds none for any exit point); otherwise unknown.
std::optional<int> portal_exit_region(const Scene& scene, const Portal& portal, const TriangleMesh& mesh) {
    Bounds exit{glm::vec3(std::numeric_limits<float>::infinity()), glm::vec3(-std::numeric_limits<float>::infinity())};
    for (const glm::vec3& corner : mesh.positions) {
        const glm::vec3 mapped = portal_point(portal.transform, corner);
        exit.min = glm::min(exit.min, mapped), exit.max = glm::max(exit.max, mapped);
    }
    for (const Region& region : scene.regions) {
        if (!region.warps_light()) continue;
        const Bounds bounds = mesh_bounds(region.mesh);
        if (glm::all(glm::lessThanEqual(exit.min, bounds.max)) && glm::all(glm::lessThanEqual(bounds.min, exit.max)))
            return std::nullopt;
    }
    return -1;
}

}  // namespace

LightPathPacket::Tables::Tables(const Scene& scene, const RayScene& rays) {
    const unsigned geometries = rays.geometry_count();
    step_.assign(std::max(geometries, 1u), kHandOver);  // a sky lane reads entry 0, unused
    first_triangle_.assign(geometries, 0);
    region_.assign(geometries, -1);
    lands_on_.assign(geometries, RTC_INVALID_GEOMETRY_ID);
    map_.assign(std::size_t(geometries) * kMapFloats, 0.0f);
    for (unsigned g = 0; g < geometries; ++g) {
        float* map = &map_[std::size_t(g) * kMapFloats];
        for (int axis = 0; axis < 3; ++axis) map[kPointMap + 4 * axis] = map[kRotation + 4 * axis] = 1;
        map[kScale] = 1;
        const Surface& surface = rays.surface(g);
        if (surface.kind == SurfaceKind::Object) step_[g] = kEndOnSolid;
        if (rays.has_stacked(g)) continue;  // what lies on its triangles is crossed with them, by LightPath
        if (surface.kind == SurfaceKind::Region && scene.regions[surface.index].warps_light()) {
            step_[g] = kCrossBoundary;
            region_[g] = surface.index;
            lands_on_[g] = g;
        } else if (surface.kind == SurfaceKind::Portal) {
            // Where rotating regions turn paths, a path carries its frame's up axis through
            // portals: LightPath's, which the packet does not keep.
            if (rays.turns_light()) continue;
            const Portal& portal = scene.portals[surface.index];
            const std::optional<int> exit_region = portal_exit_region(scene, portal, *surface.mesh);
            if (!exit_region) continue;
            step_[g] = kCrossPortal;
            region_[g] = *exit_region;
            // The twin's triangles mirror ours.
            lands_on_[g] = portal.twin >= 0 ? rays.portal_geometry(portal.twin) : RTC_INVALID_GEOMETRY_ID;
            const glm::dmat3 rotation = glm::mat3_cast(portal.transform.rotation);
            for (int row = 0; row < 3; ++row) {
                for (int column = 0; column < 3; ++column) {
                    map[kPointMap + 3 * row + column] = float(portal.transform.scale * rotation[column][row]);
                    map[kRotation + 3 * row + column] = float(rotation[column][row]);
                }
                map[kTranslation + row] = float(portal.transform.translation[row]);
            }
            map[kScale] = float(portal.transform.scale);
        } else {
            continue;
        }
        first_triangle_[g] = int(normals_.size() / 3);
        for (std::size_t t = 0; t < surface.mesh->triangles.size(); ++t) {
            const glm::uvec3& triangle = surface.mesh->triangles[t];
            for (unsigned corner : {triangle.x, triangle.y, triangle.z})
                for (int axis = 0; axis < 3; ++axis) corners_.push_back(surface.mesh->positions[corner][axis]);
            for (int axis = 0; axis < 3; ++axis) normals_.push_back(surface.normals[t][axis]);
        }
    }
    // Lanes that cross nothing read triangle 0 all the same: it must exist.
    corners_.resize(std::max<std::size_t>(corners_.size(), 9));
    normals_.resize(std::max<std::size_t>(normals_.size(), 3));
    regions_ = int(scene.regions.size());
    warp_factor_.assign(scene.regions.size() + 1, 0);
    axis_x_.assign(scene.regions.size() + 1, 0), axis_y_ = axis_x_, axis_z_ = axis_x_;
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
        if (!scene.regions[r].warps_light()) continue;
        const Warp<float> warp(scene.regions[r].warped);
        warp_factor_[r + 1] = warp.factor;
        axis_x_[r + 1] = warp.axis.x, axis_y_[r + 1] = warp.axis.y, axis_z_[r + 1] = warp.axis.z;
    }
}

void LightPathPacket::start(std::uint32_t lanes, const glm::vec3& origin, const float* dx, const float* dy, const float* dz,
                            int warped_region, int max_portal_crossings, const Tables& tables) {
    const int r = warped_region + 1, limit = boundary_crossing_limit(tables.regions_, max_portal_crossings);
    const float factor = tables.warp_factor_[r], ax = tables.axis_x_[r], ay = tables.axis_y_[r], az = tables.axis_z_[r];
    // All lanes in one loop of selects: written lane by lane, the stores would stall advance's
    // vector loads of the same arrays.
    alignas(64) int starts[kLanes];
    for (int k = 0; k < kLanes; ++k) starts[k] = int(lanes >> k & 1u);
    const float x = origin.x, y = origin.y, z = origin.z;
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        const int on = -starts[k];
        float wx, wy, wz;
        Warp<float>::apply(factor, ax, ay, az, dx[k], dy[k], dz[k], wx, wy, wz);
        fx_[k] = pick(on, x, fx_[k]), fy_[k] = pick(on, y, fy_[k]), fz_[k] = pick(on, z, fz_[k]);
        ox_[k] = pick(on, x, ox_[k]), oy_[k] = pick(on, y, oy_[k]), oz_[k] = pick(on, z, oz_[k]);
        ix_[k] = pick(on, dx[k], ix_[k]), iy_[k] = pick(on, dy[k], iy_[k]), iz_[k] = pick(on, dz[k], iz_[k]);
        vx_[k] = pick(on, wx, vx_[k]), vy_[k] = pick(on, wy, vy_[k]), vz_[k] = pick(on, wz, vz_[k]);
        per_world_[k] = pick(on, 1 / std::sqrt(wx * wx + wy * wy + wz * wz), per_world_[k]);
        apparent_[k] = pick(on, 0.0f, apparent_[k]), intended_distance_[k] = pick(on, 0.0f, intended_distance_[k]);
        region_[k] = pick(on, warped_region, region_[k]);
        boundary_crossings_[k] = pick(on, 0, boundary_crossings_[k]);
        boundary_limit_[k] = pick(on, limit, boundary_limit_[k]);
        scale_[k] = pick(on, 1.0f, scale_[k]);
        portal_crossings_[k] = pick(on, 0, portal_crossings_[k]);
        portal_limit_[k] = pick(on, max_portal_crossings, portal_limit_[k]);
        skip_geometry_[k] = pick(on, RTC_INVALID_GEOMETRY_ID, skip_geometry_[k]);
    }
    active_ |= lanes;
    ended_ &= ~lanes;
}

std::uint32_t LightPathPacket::advance(const PacketHits& hits, const Tables& tables, const int* avatar_met,
                                       const float* avatar_met_t) {
    // Copied, so that GCC knows the packet's stores cannot change them.
    alignas(64) unsigned hit_geometry[kLanes], hit_primitive[kLanes];
    alignas(64) float hit_u[kLanes], hit_v[kLanes], hit_t[kLanes];
    std::memcpy(hit_geometry, hits.geometry, sizeof hit_geometry);
    std::memcpy(hit_primitive, hits.primitive, sizeof hit_primitive);
    std::memcpy(hit_u, hits.u, sizeof hit_u);
    std::memcpy(hit_v, hits.v, sizeof hit_v);
    std::memcpy(hit_t, hits.t, sizeof hit_t);
    alignas(64) int avatar[kLanes];
    alignas(64) float avatar_t[kLanes];
    if (avatar_met) {
        std::memcpy(avatar, avatar_met, sizeof avatar);
        std::memcpy(avatar_t, avatar_met_t, sizeof avatar_t);
    } else {
        std::fill_n(avatar, kLanes, -1), std::fill_n(avatar_t, kLanes, 0.0f);
    }
    // What each lane does, in vector loops: each rule below overrides those above it.
    alignas(64) int step[kLanes], active[kLanes], is_handed[kLanes], is_ending[kLanes], is_crossing[kLanes], is_portal[kLanes];
    for (int k = 0; k < kLanes; ++k) active[k] = -int(active_ >> k & 1u);
    const std::int32_t* step_of = tables.step_.data();
    alignas(64) int met[kLanes];  // what meeting each lane's geometry does (the sky: entry 0, unused)
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        // An int index, masked rather than selected: GCC then gathers with 32-bit indices.
        const int geometry = int(hit_geometry[k]);
        met[k] = step_of[geometry & -int(hit_geometry[k] != RTC_INVALID_GEOMETRY_ID)];
    }
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        // Conditions as ints, combined as masks: GCC vectorises no select on a combination of bools.
        const int kind = met[k];
        const int boundary_exhausted = int(kind == kCrossBoundary) & int(boundary_crossings_[k] >= boundary_limit_[k]);
        const int portal_exhausted = int(kind == kCrossPortal) & int(portal_crossings_[k] == portal_limit_[k]);
        // Met the surface it left: LightPath looks beyond it.
        const int left = int(hit_geometry[k] == skip_geometry_[k]) & int(hit_primitive[k] == skip_primitive_[k]);
        const int sky = int(hit_geometry[k] == RTC_INVALID_GEOMETRY_ID);
        int s = pick(-(boundary_exhausted | portal_exhausted), int(kEndExhausted), kind);
        s = pick(-left, int(kHandOver), s);
        s = pick(-sky, int(kEndInSky), s);
        s = pick(-int(avatar[k] >= 0), int(kEndOnAvatar), s);
        s = pick(active[k], s, int(kInactive));
        step[k] = s;
        is_handed[k] = -int(s == kHandOver);
        is_ending[k] = -(int(s == kEndInSky) | int(s == kEndOnSolid) | int(s == kEndOnAvatar) | int(s == kEndExhausted));
        is_crossing[k] = -(int(s == kCrossBoundary) | int(s == kCrossPortal));
        is_portal[k] = -int(s == kCrossPortal);
    }
    const std::uint32_t handed = lane_bits<kLanes>(is_handed), ending = lane_bits<kLanes>(is_ending),
                        crossing = lane_bits<kLanes>(is_crossing), through_portals = lane_bits<kLanes>(is_portal);
    const float* corners = tables.corners_.data();
    const float* normals = tables.normals_.data();
    const float* maps = tables.map_.data();
    const int* first_triangle = tables.first_triangle_.data();
    const int* region_beyond = tables.region_.data();
    const unsigned* lands_on = tables.lands_on_.data();
    const float *factor = tables.warp_factor_.data(), *axis_x = tables.axis_x_.data(), *axis_y = tables.axis_y_.data(),
                *axis_z = tables.axis_z_.data();
    // LightPath::advance for portals, boundaries and ends, lane by lane in selects, each loop run
    // only when some lane takes its step: most steps cross nothing, or end no path. A boundary is
    // crossed as a portal that maps every point to itself (a map left out where no lane crosses a
    // portal). Crossing lanes mostly cross one element, often one triangle of it (a packet spans a
    // few pixels): then what is known of it is read once, not gathered lane by lane.
    // Inlined, each of its forms (and so is cross, below): a loop left in a function of its own
    // stores through pointers that may alias its captures, and GCC does not vectorise it.
    auto cross_elements = [&](auto mapped, auto geometry_of, auto triangle_of) __attribute__((always_inline)) {
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            const int portal = step[k] == kCrossPortal;
            const int cross = portal | int(step[k] == kCrossBoundary);
            const int geometry = geometry_of(k, cross);
            const int triangle = triangle_of(k, cross, geometry);
            const float u = hit_u[k], v = hit_v[k], w = 1 - u - v;
            const int c = 9 * triangle;  // indices, not pointers: GCC gathers through no selected pointers
            // From the element's triangle, measured from the surface left, as LightPath measures.
            const float px = w * corners[c] + u * corners[c + 3] + v * corners[c + 6];
            const float py = w * corners[c + 1] + u * corners[c + 4] + v * corners[c + 7];
            const float pz = w * corners[c + 2] + u * corners[c + 5] + v * corners[c + 8];
            const float ex = px - fx_[k], ey = py - fy_[k], ez = pz - fz_[k];
            const float world = std::sqrt(ex * ex + ey * ey + ez * ez);
            const float intended = world * per_world_[k];
            apparent_[k] += cross ? std::min(world, intended) / scale_[k] : 0.0f;
            intended_distance_[k] += cross ? intended : 0.0f;

            // Through the element: the exit point, and the intended direction and normal there.
            const int m = Tables::kMapFloats * geometry;
            float hx = px, hy = py, hz = pz, jx = ix_[k], jy = iy_[k], jz = iz_[k];
            float nx = normals[3 * triangle], ny = normals[3 * triangle + 1], nz = normals[3 * triangle + 2];
            float magnify = 1;
            if constexpr (decltype(mapped)::value) {
                auto map_point = [&](int row) {
                    const int r = m + Tables::kPointMap + 3 * row;
                    return maps[r] * px + maps[r + 1] * py + maps[r + 2] * pz + maps[m + Tables::kTranslation + row];
                };
                auto turn = [&](int row, float x, float y, float z) {
                    const int r = m + Tables::kRotation + 3 * row;
                    return maps[r] * x + maps[r + 1] * y + maps[r + 2] * z;
                };
                hx = map_point(0), hy = map_point(1), hz = map_point(2);
                jx = turn(0, ix_[k], iy_[k], iz_[k]), jy = turn(1, ix_[k], iy_[k], iz_[k]), jz = turn(2, ix_[k], iy_[k], iz_[k]);
                const float n0 = nx, n1 = ny, n2 = nz;
                nx = turn(0, n0, n1, n2), ny = turn(1, n0, n1, n2), nz = turn(2, n0, n1, n2);
                magnify = maps[m + Tables::kScale];
            }

            // Beyond a portal, the region its exit lies in. Beyond a boundary, entering (moving
            // against its outward normal) its region, or leaving it for none; in masks (-1: all
            // bits), which GCC turns into 32-bit gather indices where selects would become 64-bit ones.
            const int beyond = region_beyond[geometry];
            const int entering = nx * vx_[k] + ny * vy_[k] + nz * vz_[k] < 0;
            const int left = region_[k] | -int(region_[k] == beyond);
            const int across = (beyond & -entering) | (left & ~-entering);
            const int crossed = (beyond & -portal) | (across & ~-portal);
            const int region = (crossed & -cross) | (region_[k] & ~-cross);
            // Lanes that cross nothing read the warp of no region (entry 0), as they read triangle
            // 0: a lane never started in this scene holds a region of another scene, or none.
            const int r = (region + 1) & -cross;
            float wx, wy, wz;
            Warp<float>::apply(factor[r], axis_x[r], axis_y[r], axis_z[r], jx, jy, jz, wx, wy, wz);
            const float speed = std::sqrt(wx * wx + wy * wy + wz * wz);
            // Off the exit on the side the path goes on to.
            const float side = nx * wx + ny * wy + nz * wz >= 0 ? 1.0f : -1.0f;
            const float qx = offset_ray_coordinate(hx, side * nx), qy = offset_ray_coordinate(hy, side * ny),
                        qz = offset_ray_coordinate(hz, side * nz);
            region_[k] = region;
            const int moved = -cross;
            ix_[k] = pick(moved, jx, ix_[k]), iy_[k] = pick(moved, jy, iy_[k]), iz_[k] = pick(moved, jz, iz_[k]);
            vx_[k] = pick(moved, wx, vx_[k]), vy_[k] = pick(moved, wy, vy_[k]), vz_[k] = pick(moved, wz, vz_[k]);
            per_world_[k] = pick(moved, 1 / speed, per_world_[k]);
            scale_[k] = pick(moved, scale_[k] * magnify, scale_[k]);
            fx_[k] = pick(moved, hx, fx_[k]), fy_[k] = pick(moved, hy, fy_[k]), fz_[k] = pick(moved, hz, fz_[k]);
            ox_[k] = pick(moved, qx, ox_[k]), oy_[k] = pick(moved, qy, oy_[k]), oz_[k] = pick(moved, qz, oz_[k]);
            skip_geometry_[k] = pick(moved, lands_on[geometry], skip_geometry_[k]);
            skip_primitive_[k] = pick(moved, hit_primitive[k], skip_primitive_[k]);
            boundary_crossings_[k] += cross & ~portal;
            portal_crossings_[k] += portal;
        }
    };
    if (crossing) {
        const int one = std::countr_zero(crossing);
        unsigned other_geometry = 0, other_primitive = 0;
        const unsigned one_geometry = hit_geometry[one], one_primitive = hit_primitive[one];
        #pragma omp simd reduction(| : other_geometry, other_primitive)
        for (int k = 0; k < kLanes; ++k) {
            other_geometry |= (hit_geometry[k] ^ one_geometry) & unsigned(is_crossing[k]);
            other_primitive |= (hit_primitive[k] ^ one_primitive) & unsigned(is_crossing[k]);
        }
        // Indices as int, masked rather than selected: GCC then gathers with 32-bit indices.
        auto lane_triangle = [&](int k, int crosses, int geometry) {
            return (first_triangle[geometry] + int(hit_primitive[k])) & -crosses;
        };
        const int geometry = int(hit_geometry[one]);
        auto cross = [&](auto geometry_of, auto triangle_of) __attribute__((always_inline)) {
            if (through_portals)
                cross_elements(std::true_type{}, geometry_of, triangle_of);
            else
                cross_elements(std::false_type{}, geometry_of, triangle_of);
        };
        if (other_geometry == 0 && other_primitive == 0) {
            const int triangle = first_triangle[geometry] + int(hit_primitive[one]);
            cross([geometry](int, int) { return geometry; }, [triangle](int, int, int) { return triangle; });
        } else if (other_geometry == 0) {
            cross([geometry](int, int) { return geometry; }, lane_triangle);
        } else {
            cross([&](int k, int crosses) { return int(hit_geometry[k]) & -crosses; }, lane_triangle);
        }
    }
    if (ending) {
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            const int solid = step[k] == kEndOnSolid, on_avatar = step[k] == kEndOnAvatar, sky = step[k] == kEndInSky;
            // Along the ray (only the length travelled is wanted of it on a solid, where the
            // point comes from the triangle), from the surface left.
            const float t = on_avatar ? avatar_t[k] : hit_t[k];
            const float px = ox_[k] + t * vx_[k], py = oy_[k] + t * vy_[k], pz = oz_[k] + t * vz_[k];
            const float ex = px - fx_[k], ey = py - fy_[k], ez = pz - fz_[k];
            const float world = std::sqrt(ex * ex + ey * ey + ez * ez);
            const float intended = world * per_world_[k];
            const int covered = solid | on_avatar;
            apparent_[k] += covered ? std::min(world, intended) / scale_[k] : 0.0f;
            intended_distance_[k] += covered ? intended : 0.0f;
            // Lanes that ended before keep their ends.
            const int ends = -(covered | sky | int(step[k] == kEndExhausted));
            const PathEndKind kind = solid       ? PathEndKind::Solid
                                     : on_avatar ? PathEndKind::Avatar
                                     : sky       ? PathEndKind::Sky
                                                 : PathEndKind::Exhausted;
            end_kind_[k] = pick(ends, int(kind), end_kind_[k]);
            end_geometry_[k] = pick(ends, hit_geometry[k], end_geometry_[k]);
            end_primitive_[k] = pick(ends, hit_primitive[k], end_primitive_[k]);
            end_u_[k] = pick(ends, hit_u[k], end_u_[k]), end_v_[k] = pick(ends, hit_v[k], end_v_[k]);
            end_avatar_[k] = pick(ends, avatar[k], end_avatar_[k]);
            end_x_[k] = pick(ends, px, end_x_[k]), end_y_[k] = pick(ends, py, end_y_[k]), end_z_[k] = pick(ends, pz, end_z_[k]);
        }
    }
    active_ &= ~(handed | ending);
    ended_ |= ending;
    return handed;
}

PathState LightPathPacket::state(int k) const {
    return {{fx_[k], fy_[k], fz_[k]}, {ox_[k], oy_[k], oz_[k]}, {ix_[k], iy_[k], iz_[k]}, region_[k], scale_[k], apparent_[k],
            intended_distance_[k], boundary_crossings_[k], portal_crossings_[k], skip_geometry_[k], skip_primitive_[k]};
}

void LightPathPacket::segments(const glm::vec3& idle_origin, const float* idle_dx, const float* idle_dy, const float* idle_dz,
                               float* ox, float* oy, float* oz, float* dx, float* dy, float* dz) const {
    alignas(64) int on[kLanes];
    for (int k = 0; k < kLanes; ++k) on[k] = -int(active_ >> k & 1u);
    const float x = idle_origin.x, y = idle_origin.y, z = idle_origin.z;
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        ox[k] = pick(on[k], ox_[k], x), oy[k] = pick(on[k], oy_[k], y), oz[k] = pick(on[k], oz_[k], z);
        dx[k] = pick(on[k], vx_[k], idle_dx[k]), dy[k] = pick(on[k], vy_[k], idle_dy[k]), dz[k] = pick(on[k], vz_[k], idle_dz[k]);
    }
}

void LightPathPacket::ends(Ends& out) const {
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        out.kind[k] = end_kind_[k];
        out.avatar[k] = end_avatar_[k];
        out.px[k] = end_x_[k], out.py[k] = end_y_[k], out.pz[k] = end_z_[k];
        out.geometry[k] = end_geometry_[k], out.primitive[k] = end_primitive_[k];
        out.u[k] = end_u_[k], out.v[k] = end_v_[k];
        out.dx[k] = vx_[k] * per_world_[k], out.dy[k] = vy_[k] * per_world_[k], out.dz[k] = vz_[k] * per_world_[k];
        out.apparent_distance[k] = apparent_[k] * scale_[k], out.intended_distance[k] = intended_distance_[k];
        out.portal_crossings[k] = portal_crossings_[k];
    }
}

}  // namespace bolyai
