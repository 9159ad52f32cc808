// One pixel's light path, step by step, in double precision: what `bolyai probe` prints, and
// what tests compare a body flying from the eye along the pixel with.
#pragma once

#include <vector>

#include "render/camera.h"
#include "scene/scene.h"
#include "space/laws.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

struct PixelProbe {
    glm::dvec3 direction{0};  // the pixel's ray from the eye, unit
    LookingFrame looking;     // the state of a body flying from the eye along it (SPEC 3.4)
    std::vector<PathEvent> events;
    BasicPathEnd<double> end;
};

// The path through the image point (x, y) in pixels (a pixel's centre is at +0.5) of a
// width x height view from the camera.
PixelProbe probe_pixel(const Scene& scene, const RayScene& rays, const Camera& camera, double x, double y, int width, int height,
                       const ChordBound& chords, int max_portal_crossings);

}  // namespace bolyai
