// Must not compile: space/ sits below render/ (server/CMakeLists.txt, Layers.SpaceCannotIncludeRender).
#include "render/renderer.h"
