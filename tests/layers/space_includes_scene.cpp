// Compiles: space/ builds on scene/ (server/CMakeLists.txt, Layers.SpaceMayIncludeScene), so the
// failures of the other probes are the layers', not the probes' own.
#include "scene/scene.h"
