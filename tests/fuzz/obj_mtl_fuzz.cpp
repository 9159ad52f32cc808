// OBJ import (tinyobjloader and our checks on what it returns) on arbitrary files. An input
// may carry an MTL file after a line "#MTL": the OBJ part can then load it with "mtllib m.mtl".
// Whatever is read must pass or fail the mesh checks without crashing.
#include <cstdint>
#include <string>

#include "fuzz_files.h"
#include "scene/mesh.h"
#include "scene/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text = bolyai::fuzz::as_text(data, size);
    std::string_view obj = text, mtl;
    if (auto split = text.find("#MTL\n"); split != std::string_view::npos) {
        obj = text.substr(0, split);
        mtl = text.substr(split + 5);
    }
    bolyai::fuzz::write_scratch("m.mtl", mtl);
    auto mesh = bolyai::read_obj(bolyai::fuzz::write_scratch("mesh.obj", obj));
    if (mesh) {
        (void)bolyai::check_mesh_geometry(mesh.value(), "fuzz");
        (void)bolyai::check_mesh_closed(mesh.value(), "fuzz");
    }
    return 0;
}
