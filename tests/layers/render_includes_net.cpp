// Must not compile: render/ sits below net/ (server/CMakeLists.txt, Layers.RenderCannotIncludeNet).
#include "net/protocol.h"
