#include "scene/thesis_import.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps keys in the order the schema lists them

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
