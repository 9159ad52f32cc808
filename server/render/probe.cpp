#include "render/probe.h"

#include "space/coincident.h"

namespace bolyai {

PixelProbe probe_pixel(const Scene& scene, const RayScene& rays, const Camera& camera, double x, double y, int width, int height,
                       const ChordBound& chords, int max_portal_crossings) {
    PixelProbe probe;
    const double tan_half_fov = std::tan(glm::radians(camera.fov_deg) / 2);
    probe.direction = glm::normalize(camera.orientation * camera_ray_direction<double>(x, y, width, height, tan_half_fov));
    probe.looking = LookingFrame::along(probe.direction, camera.up);
    BasicRayStart<double> start{camera.position, probe.direction, warped_region_at(scene, glm::vec3(camera.position)), 1.0,
                                camera.up, rotating_regions_beyond(scene, camera.position, probe.direction), chords};
    BasicLightPath<double> path(scene, rays, start, max_portal_crossings, {});
    path.record(&probe.events);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    while (!path.done()) path.advance_single(context);
    probe.end = path.end();
    return probe;
}

}  // namespace bolyai
