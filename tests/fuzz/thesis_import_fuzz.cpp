// The thesis' OBJ (with element lines) and MTL parsers on arbitrary text. The first byte picks
// the role the file plays: o, p, w, s, r (object, portal, warped, scaling, rotating) in the seeds,
// any other byte by its value modulo 5. A parsed OBJ's clean copy must parse again to the same geometry: the
// importer writes such copies for the scenes to load.
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_files.h"
#include "scene/thesis_files.h"

namespace {

using namespace bolyai;

bool same_geometry(const ThesisGeometry& a, const ThesisGeometry& b) {
    if (a.positions.size() != b.positions.size() || a.texcoords.size() != b.texcoords.size() ||
        a.faces.size() != b.faces.size())
        return false;
    for (std::size_t f = 0; f < a.faces.size(); ++f) {
        if (a.faces[f].size() != b.faces[f].size()) return false;
        for (std::size_t c = 0; c < a.faces[f].size(); ++c)
            if (a.faces[f][c].position != b.faces[f][c].position || a.faces[f][c].texcoord != b.faces[f][c].texcoord)
                return false;
    }
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    constexpr ThesisRole roles[] = {ThesisRole::Object, ThesisRole::Portal, ThesisRole::Warped, ThesisRole::Scaling,
                                    ThesisRole::Rotating};
    constexpr std::string_view letters = "opwsr";
    auto letter = letters.find(char(data[0]));
    ThesisRole role = roles[letter != std::string_view::npos ? letter : data[0] % 5];
    std::string text(fuzz::as_text(data + 1, size - 1));

    std::istringstream obj_in(text);
    auto obj = parse_thesis_obj(obj_in, "fuzz.obj", role);
    if (obj) {
        std::ostringstream clean;
        write_clean_obj(clean, obj->geometry, "fuzz.obj");
        std::istringstream again(clean.str());
        auto reread = parse_thesis_obj(again, "clean.obj", ThesisRole::Object);
        if (!reread || !same_geometry(reread->geometry, obj->geometry)) __builtin_trap();
    }
    std::istringstream mtl_in(text);
    (void)parse_thesis_mtl(mtl_in, "fuzz.mtl");
    return 0;
}
