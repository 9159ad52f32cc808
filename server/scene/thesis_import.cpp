#include "scene/thesis_import.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps keys in the order the schema lists them
using Tokens = std::vector<std::string>;

Error at_line(const std::string& source, int line, const std::string& what) {
    return Error{source + ":" + std::to_string(line) + ": " + what};
}

Error cannot_open(const fs::path& path) {
    std::error_code ignored;
    return Error{path.string() + (fs::exists(path, ignored) ? ": cannot read the file" : ": no such file")};
}

// Whitespace-separated words (a CRLF file's '\r' included) before any '#' comment.
Tokens split_line(std::string_view line) {
    line = line.substr(0, line.find('#'));
    Tokens tokens;
    std::istringstream words{std::string(line)};
    for (std::string word; words >> word;) tokens.push_back(word);
    return tokens;
}

// What followed the keyword, for messages: got "1 x 2", or got nothing.
std::string what_was_given(const Tokens& tokens) {
    if (tokens.size() < 2) return "got nothing";
    std::string joined;
    for (std::size_t t = 1; t < tokens.size(); ++t) joined += (t > 1 ? " " : "") + tokens[t];
    return "got \"" + joined + "\"";
}

std::optional<double> parse_number(std::string_view token) {
    if (token.starts_with('+')) token.remove_prefix(1);  // from_chars rejects a leading '+'
    double value = 0;
    auto [end, status] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (status != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

std::optional<int> parse_int(std::string_view token) {
    int value = 0;
    auto [end, status] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (status != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

std::string count_phrase(std::size_t least, std::size_t most) {
    std::string numbers = most == 1 ? " number" : " numbers";
    if (least == most) return std::to_string(least) + numbers;
    return std::to_string(least) + " to " + std::to_string(most) + numbers;
}

// The numbers after the keyword, between least and most of them.
Expected<std::vector<double>> numbers_after(const Tokens& tokens, std::size_t least, std::size_t most,
                                            const std::string& source, int line) {
    std::vector<double> numbers;
    for (std::size_t t = 1; t < tokens.size(); ++t) {
        auto number = parse_number(tokens[t]);
        if (!number) break;
        numbers.push_back(*number);
    }
    bool all_numbers = numbers.size() + 1 == tokens.size();
    if (!all_numbers || numbers.size() < least || numbers.size() > most)
        return at_line(source, line, "expected " + count_phrase(least, most) + " after '" + tokens[0] + "', " +
                                         what_was_given(tokens));
    return numbers;
}

ThesisVec3 vec3(const std::vector<double>& numbers) { return {numbers[0], numbers[1], numbers[2]}; }

bool is_zero(const ThesisVec3& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

// ---- element lines ---------------------------------------------------------------------------

struct ElementKey {
    std::string_view keyword;
    std::size_t least, most;  // numbers after the keyword
    std::string_view meaning;
};

// The exit may carry a homogeneous w (portal1.obj writes "e 10000.0 25.0 0.0 1.0").
constexpr ElementKey portal_keys[] = {{"c", 3, 3, "portal centre"}, {"e", 3, 4, "portal exit"}};
constexpr ElementKey warped_keys[] = {
    {"c", 1, 1, "compressed flag"}, {"d", 3, 3, "tunnel direction"}, {"i", 1, 1, "intensity"}};
constexpr ElementKey scaling_keys[] = {
    {"d", 3, 3, "tunnel direction"}, {"i", 1, 1, "final size"}, {"l", 1, 1, "tunnel length"}, {"c", 1, 1, "ceiling y"}};
constexpr ElementKey rotating_keys[] = {
    {"d", 3, 3, "tunnel direction"}, {"i", 1, 1, "total rotation in degrees"}, {"a", 3, 3, "rotation axis flags"},
    {"l", 1, 1, "tunnel length"}};

std::span<const ElementKey> element_keys(ThesisRole role) {
    switch (role) {
        case ThesisRole::Portal: return portal_keys;
        case ThesisRole::Warped: return warped_keys;
        case ThesisRole::Scaling: return scaling_keys;
        case ThesisRole::Rotating: return rotating_keys;
        case ThesisRole::Object: break;
    }
    return {};
}

std::string_view role_name(ThesisRole role) {
    switch (role) {
        case ThesisRole::Portal: return "portal";
        case ThesisRole::Warped: return "warped tunnel";
        case ThesisRole::Scaling: return "shrinking tunnel";
        case ThesisRole::Rotating: return "rotation tunnel";
        case ThesisRole::Object: break;
    }
    return "object";
}

struct ElementLine {
    int line = 0;
    std::vector<double> numbers;
};
using ElementLines = std::map<std::string, ElementLine, std::less<>>;

Error value_error(const std::string& source, const ElementLine& line, const std::string& what) {
    return at_line(source, line.line, what);
}

Expected<ThesisElement> portal_from(const ElementLines& lines, const std::string& source) {
    const ElementLine& exit = lines.at("e");
    ThesisVec3 point = vec3(exit.numbers);
    if (exit.numbers.size() == 4) {
        const double w = exit.numbers[3];
        if (w == 0) return value_error(source, exit, "expected w != 0 as the fourth number after 'e' (the exit is a point)");
        for (double& coordinate : point) coordinate /= w;
    }
    return ThesisElement{ThesisPortal{vec3(lines.at("c").numbers), point}};
}

Expected<ThesisElement> warped_from(const ElementLines& lines, const std::string& source) {
    const ElementLine &flag = lines.at("c"), &direction = lines.at("d"), &intensity = lines.at("i");
    if (flag.numbers[0] != 0 && flag.numbers[0] != 1)
        return value_error(source, flag, "expected 0 (stretched) or 1 (compressed) after 'c'");
    if (is_zero(vec3(direction.numbers))) return value_error(source, direction, "expected a non-zero direction after 'd'");
    bool compressed = flag.numbers[0] == 1;
    double i = intensity.numbers[0];
    // W = I - i*a*a^T of a stretched tunnel is singular at i = 1 (the thesis' "endless" tunnel).
    if (i <= 0 || (!compressed && i >= 1))
        return value_error(source, intensity,
                           compressed ? "expected an intensity > 0 after 'i'"
                                      : "expected an intensity between 0 and 1 (both excluded) after 'i' of a stretched tunnel");
    return ThesisElement{ThesisWarped{compressed, vec3(direction.numbers), i}};
}

Expected<ThesisElement> scaling_from(const ElementLines& lines, const std::string& source) {
    const ElementLine &direction = lines.at("d"), &size = lines.at("i"), &length = lines.at("l"),
                      &ceiling = lines.at("c");
    if (is_zero(vec3(direction.numbers))) return value_error(source, direction, "expected a non-zero direction after 'd'");
    if (size.numbers[0] <= 0) return value_error(source, size, "expected a final size > 0 after 'i'");
    if (length.numbers[0] <= 0) return value_error(source, length, "expected a length > 0 after 'l'");
    return ThesisElement{
        ThesisScaling{vec3(direction.numbers), size.numbers[0], length.numbers[0], ceiling.numbers[0]}};
}

Expected<ThesisElement> rotating_from(const ElementLines& lines, const std::string& source) {
    const ElementLine &direction = lines.at("d"), &angle = lines.at("i"), &flags = lines.at("a"),
                      &length = lines.at("l");
    if (is_zero(vec3(direction.numbers))) return value_error(source, direction, "expected a non-zero direction after 'd'");
    bool flags_binary = std::all_of(flags.numbers.begin(), flags.numbers.end(), [](double f) { return f == 0 || f == 1; });
    if (!flags_binary || is_zero(vec3(flags.numbers)))
        return value_error(source, flags, "expected three 0/1 axis flags, not all 0, after 'a'");
    if (length.numbers[0] <= 0) return value_error(source, length, "expected a length > 0 after 'l'");
    return ThesisElement{
        ThesisRotating{vec3(direction.numbers), angle.numbers[0], vec3(flags.numbers), length.numbers[0]}};
}

Expected<ThesisElement> element_from(ThesisRole role, const ElementLines& lines, const std::string& source) {
    for (const ElementKey& key : element_keys(role))
        if (!lines.contains(key.keyword))
            return Error{source + ": missing the '" + std::string(key.keyword) + "' line (" + std::string(key.meaning) +
                         ") that a " + std::string(role_name(role)) + " file needs"};
    switch (role) {
        case ThesisRole::Portal: return portal_from(lines, source);
        case ThesisRole::Warped: return warped_from(lines, source);
        case ThesisRole::Scaling: return scaling_from(lines, source);
        case ThesisRole::Rotating: return rotating_from(lines, source);
        case ThesisRole::Object: break;
    }
    return ThesisElement{};
}

// ---- OBJ -------------------------------------------------------------------------------------

struct ObjState {
    ThesisGeometry geometry;
    std::vector<int> face_lines;  // per face, for index errors found at the end of the file
    ElementLines elements;
};

// OBJ indices are 1-based, or negative to count back from the last one defined so far.
std::optional<int> resolve_index(int index, std::size_t defined_so_far) {
    if (index > 0) return index - 1;
    if (index < 0 && std::size_t(-static_cast<long long>(index)) <= defined_so_far) return int(defined_so_far) + index;
    return std::nullopt;
}

std::vector<std::string_view> split_at_slashes(std::string_view token) {
    std::vector<std::string_view> parts;
    for (std::size_t slash; (slash = token.find('/')) != std::string_view::npos; token.remove_prefix(slash + 1))
        parts.push_back(token.substr(0, slash));
    parts.push_back(token);
    return parts;
}

// "a", "a/b", "a//n" or "a/b/n"; the normal is dropped.
std::optional<ThesisCorner> parse_corner(std::string_view token, const ThesisGeometry& geometry) {
    std::vector<std::string_view> parts = split_at_slashes(token);
    if (parts.size() > 3) return std::nullopt;
    auto position = parse_int(parts[0]);
    auto resolved_position = position ? resolve_index(*position, geometry.positions.size()) : std::nullopt;
    if (!resolved_position) return std::nullopt;
    ThesisCorner corner{*resolved_position, -1};
    if (parts.size() > 1 && !parts[1].empty()) {
        auto texcoord = parse_int(parts[1]);
        auto resolved_texcoord = texcoord ? resolve_index(*texcoord, geometry.texcoords.size()) : std::nullopt;
        if (!resolved_texcoord) return std::nullopt;
        corner.texcoord = *resolved_texcoord;
    }
    if (parts.size() > 2 && !parse_int(parts[2])) return std::nullopt;
    return corner;
}

Expected<void> parse_face(const Tokens& tokens, int line, const std::string& source, ObjState& state) {
    if (tokens.size() < 4) return at_line(source, line, "expected at least 3 vertices after 'f'");
    std::vector<ThesisCorner> face;
    for (std::size_t t = 1; t < tokens.size(); ++t) {
        auto corner = parse_corner(tokens[t], state.geometry);
        if (!corner)
            return at_line(source, line, "expected vertex references like 1, 1/1, 1//1 or 1/1/1 after 'f', got \"" +
                                             tokens[t] + "\"");
        face.push_back(*corner);
    }
    state.geometry.faces.push_back(std::move(face));
    state.face_lines.push_back(line);
    return {};
}

Expected<void> parse_element_line(const Tokens& tokens, const ElementKey& key, int line, const std::string& source,
                                  ObjState& state) {
    auto numbers = numbers_after(tokens, key.least, key.most, source, line);
    if (!numbers) return Error{numbers.error()};
    auto [existing, inserted] = state.elements.try_emplace(tokens[0], ElementLine{line, std::move(*numbers)});
    if (!inserted)
        return at_line(source, line,
                       "a second '" + tokens[0] + "' line (the first is on line " + std::to_string(existing->second.line) + ")");
    return {};
}

const ElementKey* find_element_key(ThesisRole role, std::string_view keyword) {
    for (const ElementKey& key : element_keys(role))
        if (key.keyword == keyword) return &key;
    return nullptr;
}

Expected<void> parse_obj_line(const Tokens& tokens, int line, const std::string& source, ThesisRole role,
                              ObjState& state) {
    const std::string& keyword = tokens[0];
    if (keyword == "v") {
        auto numbers = numbers_after(tokens, 3, 4, source, line);  // x y z [w]
        if (!numbers) return Error{numbers.error()};
        state.geometry.positions.push_back(vec3(*numbers));
    } else if (keyword == "vt") {
        auto numbers = numbers_after(tokens, 1, 3, source, line);  // u [v [w]]
        if (!numbers) return Error{numbers.error()};
        state.geometry.texcoords.push_back({(*numbers)[0], numbers->size() > 1 ? (*numbers)[1] : 0.0});
    } else if (keyword == "f") {
        return parse_face(tokens, line, source, state);
    } else if (const ElementKey* key = find_element_key(role, keyword)) {
        return parse_element_line(tokens, *key, line, source, state);
    }
    return {};
}

// Positive indices may point forward, so ranges are known only once the file is read.
Expected<void> check_face_indices(const ObjState& state, const std::string& source) {
    const ThesisGeometry& geometry = state.geometry;
    for (std::size_t f = 0; f < geometry.faces.size(); ++f)
        for (const ThesisCorner& corner : geometry.faces[f]) {
            if (std::size_t(corner.position) >= geometry.positions.size())
                return at_line(source, state.face_lines[f],
                               "vertex " + std::to_string(corner.position + 1) + " does not exist (the file has " +
                                   std::to_string(geometry.positions.size()) + ")");
            if (corner.texcoord >= 0 && std::size_t(corner.texcoord) >= geometry.texcoords.size())
                return at_line(source, state.face_lines[f],
                               "texture coordinate " + std::to_string(corner.texcoord + 1) +
                                   " does not exist (the file has " + std::to_string(geometry.texcoords.size()) + ")");
        }
    return {};
}

// ---- MTL -------------------------------------------------------------------------------------

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

double* material_field(ThesisMaterial& material, std::string_view keyword) {
    if (keyword == "ka") return &material.ka;
    if (keyword == "kd") return &material.kd;
    if (keyword == "ks") return &material.ks;
    if (keyword == "ns") return &material.ns;
    return nullptr;
}

// ---- writing ---------------------------------------------------------------------------------

std::string format_number(double value) {
    char buffer[32];  // the longest shortest-round-trip double is 24 characters
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

Expected<void> write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) return Error{path.string() + ": cannot write the file"};
    return {};
}

Expected<void> create_folder(const fs::path& folder) {
    std::error_code error;
    fs::create_directories(folder, error);
    if (error) return Error{folder.string() + ": cannot create the folder (" + error.message() + ")"};
    return {};
}

// ---- scene file ------------------------------------------------------------------------------

struct SceneDocument {
    Json textures = Json::object(), materials = Json::object();
    Json objects = Json::array(), portals = Json::array(), regions = Json::array();
};

std::string stem_of(const std::string& file) { return fs::path(file).stem().string(); }

Json light_json(const ThesisLight& light) {
    if (light.kind == ThesisLight::Kind::Point)
        return {{"type", "point"}, {"position", light.vector},
                {"intensity", point_intensity_from_thesis(light.thesis_intensity)}};
    return {{"type", "distant"}, {"direction", light.vector},
            {"intensity", distant_intensity_from_thesis(light.thesis_intensity)}};
}

template <typename... Handlers>
struct Overloaded : Handlers... {
    using Handlers::operator()...;
};
// Clang 14 (the fuzz build) does not deduce aggregate template arguments without it.
template <typename... Handlers>
Overloaded(Handlers...) -> Overloaded<Handlers...>;

void add_element(SceneDocument& document, const std::string& name, const Json& mesh, const ThesisElement& element) {
    auto region = [&](const char* kind) { return Json{{"name", name}, {"kind", kind}, {"mesh", mesh}}; };
    std::visit(Overloaded{
                   [](std::monostate) {},
                   [&](const ThesisPortal& portal) {
                       document.portals.push_back(
                           {{"name", name}, {"mesh", mesh}, {"centre", portal.centre}, {"exit", portal.exit}});
                   },
                   [&](const ThesisWarped& warped) {
                       Json json = region("warped");
                       json["axis"] = warped.axis;
                       json["mode"] = warped.compressed ? "compressed" : "stretched";
                       json["intensity"] = warped.intensity;
                       document.regions.push_back(std::move(json));
                   },
                   [&](const ThesisScaling& scaling) {
                       Json json = region("scaling");
                       json["axis"] = scaling.axis;
                       json["final_size"] = scaling.final_size;
                       json["length"] = scaling.length;
                       json["ceiling"] = scaling.ceiling;
                       document.regions.push_back(std::move(json));
                   },
                   [&](const ThesisRotating& rotating) {
                       Json json = region("rotating");
                       json["axis"] = rotating.axis;
                       json["angle_deg"] = rotating.angle_deg;
                       json["body_axis"] = rotating.body_axis;
                       json["length"] = rotating.length;
                       document.regions.push_back(std::move(json));
                   },
               },
               element);
}

// Resource files are read from source, and written (clean OBJ copies) or copied (images) into
// target, which the scene files name as relative.
struct SceneFolders {
    fs::path source, target;
    std::string relative;
};

Expected<void> copy_resource(const std::string& file, const SceneFolders& folders) {
    const fs::path from = folders.source / file;
    std::error_code error;
    if (!fs::is_regular_file(from, error)) return cannot_open(from);
    fs::copy_file(from, folders.target / file, fs::copy_options::overwrite_existing, error);
    if (error) return Error{(folders.target / file).string() + ": cannot write the file (" + error.message() + ")"};
    return {};
}

Expected<void> add_object(SceneDocument& document, const ThesisPart& part, const Json& mesh, const SceneFolders& folders) {
    auto material = read_thesis_mtl(folders.source / part.material);
    if (!material) return Error{material.error()};
    auto copied = copy_resource(part.texture, folders);
    if (!copied) return copied;
    const std::string name = stem_of(part.file), texture = stem_of(part.texture);
    document.textures[texture] = {{"file", folders.relative + "/" + part.texture}};
    // One material per object: the thesis pairs an MTL with a texture object by object.
    document.materials[name] = {{"texture", texture}, {"ka", material->ka}, {"kd", material->kd},
                                {"ks", material->ks}, {"ns", material->ns}};
    document.objects.push_back({{"name", name}, {"mesh", mesh}, {"material", name}});
    return {};
}

// The thesis looks a texture coordinate v up from the image's top row; OBJ readers (ours too)
// from its bottom row, so the clean copy holds 1 - v.
void count_texture_rows_from_the_top(ThesisGeometry& geometry) {
    for (auto& texcoord : geometry.texcoords) texcoord[1] = 1 - texcoord[1];
}

Expected<void> import_part(const ThesisPart& part, const SceneFolders& folders, SceneDocument& document) {
    auto obj = read_thesis_obj(folders.source / part.file, part.role);
    if (!obj) return Error{obj.error()};
    count_texture_rows_from_the_top(obj->geometry);
    std::ostringstream clean;
    write_clean_obj(clean, obj->geometry, part.file);
    auto written = write_text(folders.target / part.file, clean.str());
    if (!written) return written;
    Json mesh = {{"obj", folders.relative + "/" + part.file}};
    if (part.role == ThesisRole::Object) return add_object(document, part, mesh, folders);
    add_element(document, stem_of(part.file), mesh, obj->element);
    return {};
}

Json scene_json(const ThesisScene& scene, SceneDocument document, const SceneFolders& folders) {
    Json json;
    json["format"] = "bolyai-scene/1";
    json["name"] = scene.name;
    json["description"] = scene.description +
                          " Imported by bolyai import-thesis from the thesis' own files: point intensities are the"
                          " thesis' times 2e4/255, distant ones divided by 255.";
    json["hint"] = scene.hint;
    json["floor_y"] = scene.floor_y;
    json["eye_height"] = scene.eye_height;
    json["start"] = {{"position", {0, 0, 0}}, {"yaw_deg", 0}, {"pitch_deg", 0}};
    json["ambient"] = Json::array({kThesisAmbient / 255, kThesisAmbient / 255, kThesisAmbient / 255});
    json["sky"] = {{"cube_cross", folders.relative + "/" + kThesisSky}};
    json["textures"] = std::move(document.textures);
    json["materials"] = std::move(document.materials);
    json["objects"] = std::move(document.objects);
    json["lights"] = Json::array();
    for (const ThesisLight& light : scene.lights) json["lights"].push_back(light_json(light));
    json["portals"] = std::move(document.portals);
    json["regions"] = std::move(document.regions);
    return json;
}

// ---- the composition table -------------------------------------------------------------------

using Kind = ThesisLight::Kind;
using Role = ThesisRole;

constexpr const char* kDiffuse = "diffuseMaterial.mtl";
constexpr const char* kPhong = "phongMaterial.mtl";

ThesisPart object(std::string file, std::string material, std::string texture) {
    return {std::move(file), Role::Object, std::move(material), std::move(texture)};
}
ThesisPart element(std::string file, ThesisRole role) { return {std::move(file), role, "", ""}; }

// Light values are the thesis' (SPEC 5); they are converted when a scene file is written.
std::vector<ThesisLight> with_distant_lights(std::vector<ThesisLight> lights) {
    lights.push_back({Kind::Distant, {-1, -1, -1}, 200});
    lights.push_back({Kind::Distant, {1, -1, 1}, 200});
    return lights;
}

// A tunnel's four wall files: prefix + Front, Back, Outer, In.
std::vector<ThesisPart> tunnel(const std::string& prefix, const std::string& floor_material, const std::string& floor_texture,
                               const std::string& wall_texture, std::vector<ThesisPart> elements) {
    std::vector<ThesisPart> parts = {object("tunnelFloor.obj", floor_material, floor_texture)};
    for (const char* wall : {"Front", "Back", "Outer", "In"}) parts.push_back(object(prefix + wall + ".obj", kPhong, wall_texture));
    parts.insert(parts.end(), elements.begin(), elements.end());
    return parts;
}

std::vector<ThesisScene> make_thesis_scenes() {
    const auto lights_4 = with_distant_lights({{Kind::Point, {650, 55, 100}, 10000}, {Kind::Point, {650, 55, -700}, 10000}});
    const auto lights_6 = with_distant_lights({{Kind::Point, {650, 70, 100}, 10000}});
    return {
        {"thesis-1-3d-portal.json", "3D portal (thesis' files)",
         "Thesis scene 1: a floor, a textured cube and a portal that is a whole cube.",
         "Turn round to the small cube behind you on the left: it is a portal. Walk into it and you come out 550 units further on, beyond the brick cube.", -200, 200,
         {object("testingCube.obj", kPhong, "wall.jpg"), object("floor.obj", kDiffuse, "tilesFloor.jpg"),
          element("portal3d.obj", Role::Portal)},
         {{Kind::Point, {100, 100, -150}, 7000}, {Kind::Distant, {-1, -1, -1}, 80}, {Kind::Distant, {1, -1, 1}, 80}}},
        {"thesis-2-simple-portal.json", "Simple portal (thesis' files)",
         "Thesis scene 2: two floors 10000 units apart and a wall whose doorway is a portal. The exit is the file's:"
         " (10000,25,0) lifts whatever is seen or reached through the portal by 50 units"
         " (scenes/thesis/2-simple-portal.json uses (10000,-25,0)). The eye is 100 above the floor at y=-100, so the"
         " start stays at the origin.",
         "Walk through the doorway ahead: you land on a second floor 10 000 units away, 50 units above it as the thesis' exit has it. There is no way back; E takes you to the start.",
         -100, 100,
         {object("portalFloor1.obj", kDiffuse, "tilesFloor2.jpg"), object("portalFloor2.obj", kDiffuse, "tilesFloor2.jpg"),
          object("simpleMidWall.obj", kDiffuse, "simplePortalTexture.jpg"),
          object("simpleFrontWall.obj", kDiffuse, "simplePortalTexture.jpg"),
          object("simpleBackWall.obj", kDiffuse, "simplePortalTexture.jpg"), element("portal1.obj", Role::Portal)},
         with_distant_lights({{Kind::Point, {10000, 100, -250}, 20000}})},
        {"thesis-3-infinite-tunnel.json", "Infinite tunnel (thesis' files)",
         "Thesis scene 3: an open-ended tunnel whose two ends are portals onto each other. The thesis gives it no floor"
         " level; walking, the eye stands 200 above the tunnel's floor at y=-200.",
         "Walk forward as long as you like: the tunnel's far end leads into its near end, so it never ends. Turn round: it goes on behind you too.",
         -200, 200,
         {object("infiniteTunnel.obj", kPhong, "rock.jpg"), element("infinitePortal1.obj", Role::Portal),
          element("infinitePortal2.obj", Role::Portal)},
         {{Kind::Point, {-200, 0, -400}, 15000}, {Kind::Point, {200, 0, -400}, 15000}}},
        {"thesis-4-compressed-tunnel.json", "Compressed tunnel (thesis' files)",
         "Thesis scene 4: a walled tunnel whose inside is a compressed warped region.",
         "The tunnel is on your right: step back (S), walk right (D) until its open end is ahead, and walk in (W). Compressed inside, it is crossed in a quarter of the steps.", -200, 200,
         tunnel("tunnel", kPhong, "tiles.jpg", "tiles3.jpg", {element("shortTunnel.obj", Role::Warped)}), lights_4},
        {"thesis-5-expanded-tunnel.json", "Expanded tunnel (thesis' files)",
         "Thesis scene 5: the tunnel of scene 4, its inside a stretched warped region.",
         "The tunnel is on your right: step back (S), walk right (D) until its open end is ahead, and walk in (W). Stretched inside, it takes five times the steps.", -200, 200,
         tunnel("tunnel", kPhong, "tiles.jpg", "tiles3.jpg", {element("longTunnel.obj", Role::Warped)}), lights_4},
        {"thesis-6-shrinking-tunnel.json", "Shrinking tunnel (thesis' files)",
         "Thesis scene 6: a taller walled tunnel whose inside is a scaling region.",
         "The tunnel on your right shrinks you: step back (S), walk right (D) until its open end is ahead, and walk in (W). Walk back through it (S) to grow again.", -200, 200,
         tunnel("shrinkTunnel", kDiffuse, "rocks2.jpg", "bricks.jpg", {element("shrinkTunnel.obj", Role::Scaling)}),
         lights_6},
        {"thesis-7-rotating-tunnel.json", "Rotating tunnel (thesis' files)",
         "Thesis scene 7: the tunnel of scene 4, its inside a rotating region.",
         "The tunnel on your right turns you upside down: step back (S), walk right (D) until its open end is ahead, and walk in (W) and on through it.", -200, 200,
         tunnel("tunnel", kDiffuse, "rocks4.jpg", "wall.jpg", {element("rotationTunnel1.obj", Role::Rotating)}), lights_6},
        {"thesis-8-rotating-tunnel-2.json", "Rotating tunnel 2 (thesis' files)",
         "Thesis scene 8: a wider walled tunnel holding two overlapping rotating regions.",
         "The wide tunnel on your right turns you as you walk along or across it: step back (S), walk right (D) until its open end is ahead, and walk in (W), then try diagonals.", -200, 200,
         tunnel("rotateTunnel", kDiffuse, "rocks4.jpg", "wall.jpg",
                {element("rotationTunnel21.obj", Role::Rotating), element("rotationTunnel22.obj", Role::Rotating)}),
         lights_6},
    };
}

}  // namespace

Expected<ThesisObj> parse_thesis_obj(std::istream& in, const std::string& source_name, ThesisRole role) {
    ObjState state;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        Tokens tokens = split_line(text);
        if (tokens.empty()) continue;
        auto parsed = parse_obj_line(tokens, line, source_name, role, state);
        if (!parsed) return Error{parsed.error()};
    }
    if (state.geometry.faces.empty()) return Error{source_name + ": the file has no faces ('f' lines)"};
    auto indices = check_face_indices(state, source_name);
    if (!indices) return Error{indices.error()};
    auto element = element_from(role, state.elements, source_name);
    if (!element) return Error{element.error()};
    return ThesisObj{std::move(state.geometry), std::move(element.value())};
}

Expected<ThesisObj> read_thesis_obj(const std::filesystem::path& path, ThesisRole role) {
    std::ifstream in(path);
    if (!in) return cannot_open(path);
    return parse_thesis_obj(in, path.string(), role);
}

Expected<ThesisMaterial> parse_thesis_mtl(std::istream& in, const std::string& source_name) {
    ThesisMaterial material;
    std::map<std::string, int> seen_on_line;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        Tokens tokens = split_line(text);
        if (tokens.empty()) continue;
        std::string keyword = lower(tokens[0]);
        double* field = material_field(material, keyword);
        if (!field) continue;
        const bool factor = keyword != "ns";  // ka, kd, ks: a grey written as one number or three
        auto numbers = numbers_after(tokens, 1, factor ? 3 : 1, source_name, line);
        if (!numbers) return Error{numbers.error()};
        if (numbers->size() == 2)
            return at_line(source_name, line, "expected 1 or 3 numbers after '" + tokens[0] + "', " + what_was_given(tokens));
        if (std::any_of(numbers->begin(), numbers->end(), [&](double x) { return x != numbers->front(); }))
            return at_line(source_name, line,
                           "expected three equal numbers (a grey) after '" + tokens[0] + "', " + what_was_given(tokens) +
                               "; Bolyai's material factors are single numbers");
        if ((*numbers)[0] < 0) return at_line(source_name, line, "expected numbers >= 0 after '" + tokens[0] + "'");
        auto [first, inserted] = seen_on_line.try_emplace(keyword, line);
        if (!inserted)
            return at_line(source_name, line,
                           "a second '" + tokens[0] + "' line (the first is on line " + std::to_string(first->second) +
                               "); a thesis MTL holds one material");
        *field = (*numbers)[0];
    }
    for (const char* keyword : {"ka", "kd", "ks", "ns"})
        if (!seen_on_line.contains(keyword))
            return Error{source_name + ": missing the '" + keyword + "' line; expected ka, kd, ks and ns"};
    return material;
}

Expected<ThesisMaterial> read_thesis_mtl(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) return cannot_open(path);
    return parse_thesis_mtl(in, path.string());
}

void write_clean_obj(std::ostream& out, const ThesisGeometry& geometry, const std::string& source_name) {
    out << "# " << source_name << " without the thesis' element lines (bolyai import-thesis)\n";
    for (const ThesisVec3& p : geometry.positions)
        out << "v " << format_number(p[0]) << ' ' << format_number(p[1]) << ' ' << format_number(p[2]) << '\n';
    for (const auto& t : geometry.texcoords) out << "vt " << format_number(t[0]) << ' ' << format_number(t[1]) << '\n';
    for (const auto& face : geometry.faces) {
        out << 'f';
        for (const ThesisCorner& corner : face) {
            out << ' ' << corner.position + 1;
            if (corner.texcoord >= 0) out << '/' << corner.texcoord + 1;
        }
        out << '\n';
    }
}

double distant_intensity_from_thesis(double thesis_intensity) { return thesis_intensity / 255; }

double point_intensity_from_thesis(double thesis_intensity) { return thesis_intensity * 2e4 / 255; }

const std::vector<ThesisScene>& thesis_scenes() {
    static const std::vector<ThesisScene> scenes = make_thesis_scenes();
    return scenes;
}

Expected<std::filesystem::path> import_thesis_scene(const ThesisScene& scene, const std::filesystem::path& resources_dir,
                                                    const std::filesystem::path& out_dir) {
    SceneFolders folders{resources_dir, out_dir / kThesisFilesFolder, kThesisFilesFolder};
    auto created = create_folder(folders.target);
    if (!created) return Error{created.error()};
    SceneDocument document;
    for (const ThesisPart& part : scene.parts) {
        auto imported = import_part(part, folders, document);
        if (!imported) return Error{imported.error()};
    }
    auto sky = copy_resource(kThesisSky, folders);
    if (!sky) return Error{sky.error()};
    fs::path scene_file = out_dir / scene.output_file;
    auto written = write_text(scene_file, scene_json(scene, std::move(document), folders).dump(2) + "\n");
    if (!written) return Error{written.error()};
    return scene_file;
}

Expected<std::vector<std::filesystem::path>> import_thesis(const std::filesystem::path& resources_dir,
                                                           const std::filesystem::path& out_dir) {
    std::error_code error;
    if (!fs::is_directory(resources_dir, error))
        return Error{resources_dir.string() + ": not a folder (expected the thesis' resources folder)"};
    std::vector<fs::path> written;
    for (const ThesisScene& scene : thesis_scenes()) {
        auto scene_file = import_thesis_scene(scene, resources_dir, out_dir);
        if (!scene_file) return Error{scene_file.error()};
        written.push_back(std::move(scene_file.value()));
    }
    return written;
}

}  // namespace bolyai
