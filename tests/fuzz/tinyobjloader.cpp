// tinyobjloader's implementation, compiled with the fuzzers' instrumentation.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
