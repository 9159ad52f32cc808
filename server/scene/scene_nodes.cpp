#include "scene/scene_nodes.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "scene/mesh.h"

namespace bolyai {
namespace {

using nlohmann::json;
using Node = JsonNode;
using SceneError = JsonError;

std::string line_and_column(const std::string& text, std::size_t byte) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return std::to_string(line) + ":" + std::to_string(column);
}

// The corners relative to offset (the anchor, or 0 for a mesh that is transformed later).
void read_extent(const Node& node, glm::vec3& min, glm::vec3& max, int allowed_flat_axes, const glm::dvec3& offset) {
    glm::dvec3 lower = node["min"].vec3() - offset, upper = node["max"].vec3() - offset;
    min = glm::vec3(lower);
    max = glm::vec3(upper);
    int flat = 0;
    for (int axis = 0; axis < 3; ++axis) {
        if (min[axis] > max[axis]) node["max"].fail("expected max >= min in every coordinate (" + std::string(1, "xyz"[axis]) + ")");
        flat += min[axis] == max[axis];
    }
    if (flat != allowed_flat_axes)
        node.fail(allowed_flat_axes == 0 ? "expected a box with positive size in x, y and z"
                                         : "expected min and max to agree in exactly one coordinate (the quad's plane)");
}

// Tiles (uv_scale > 0) start where the file's origin is, not the anchor's.
glm::vec3 uv_shift(const glm::dvec3& offset, float uv_scale) {
    return uv_scale > 0 ? glm::vec3(glm::mod(offset, glm::dvec3(uv_scale))) : glm::vec3(0);
}

}  // namespace

nlohmann::json read_scene_document(const std::filesystem::path& path) {
    std::ifstream file(path);
    if (!file) throw SceneError{path.string() + ": cannot open the scene file"};
    std::stringstream buffer;
    buffer << file.rdbuf();
    std::string text = buffer.str();
    json document;
    try {
        document = json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann reports a byte offset; people look for a line and column.
        std::string what = e.what();
        auto detail = what.find("syntax error");
        throw SceneError{path.string() + ":" + line_and_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                         ": invalid JSON: " + (detail == std::string::npos ? what : what.substr(detail))};
    } catch (const json::out_of_range& e) {
        // Numbers beyond double range (1e999) fail while parsing, before any path is known.
        std::string what = e.what();
        auto detail = what.find("number overflow");
        throw SceneError{path.string() + ": " + (detail == std::string::npos ? what : what.substr(detail)) +
                         "; expected finite numbers"};
    }
    return document;
}

TriangleMesh read_box(const JsonNode& node, float uv_scale, const glm::dvec3& offset) {
    node.object({"min", "max", "omit", "facing"});
    glm::vec3 min, max;
    read_extent(node, min, max, 0, offset);
    BoxFaces faces;
    if (node.has("omit")) {
        Node omit = node["omit"];
        omit.array();
        for (std::size_t i = 0; i < omit.size(); ++i) {
            static const char* names[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
            std::string face = omit.at(i).one_of({"-x", "+x", "-y", "+y", "-z", "+z"});
            for (int f = 0; f < 6; ++f)
                if (face == names[f]) faces.present[f] = false;
        }
    }
    Facing facing = node.has("facing") && node["facing"].one_of({"outward", "inward"}) == "inward" ? Facing::Inward
                                                                                                     : Facing::Outward;
    return make_box(min, max, faces, facing, uv_scale, uv_shift(offset, uv_scale));
}

TriangleMesh read_quad(const JsonNode& node, float uv_scale, const glm::dvec3& offset) {
    node.object({"min", "max", "facing"});
    glm::vec3 min, max;
    read_extent(node, min, max, 1, offset);
    int axis = min.x == max.x ? 0 : min.y == max.y ? 1 : 2;
    bool positive = true;
    if (node.has("facing")) {
        std::string facing = node["facing"].one_of({"-x", "+x", "-y", "+y", "-z", "+z"});
        if (facing[1] - 'x' != axis)
            node["facing"].fail("expected the quad to face along " + std::string(1, char('x' + axis)) +
                                ", the axis its min and max agree in");
        positive = facing[0] == '+';
    }
    return make_quad(min, max, axis, positive, uv_scale, uv_shift(offset, uv_scale));
}

Similarity read_similarity(const JsonNode& node) {
    node.object({"scale", "rotation", "translation"});
    Similarity t;
    if (node.has("scale")) t.scale = node["scale"].positive();
    if (node.has("rotation")) {
        Node r = node["rotation"];
        r.object({"axis", "angle_deg"});
        t.rotation = glm::angleAxis(glm::radians(r["angle_deg"].number()), r["axis"].axis());
    }
    if (node.has("translation")) t.translation = node["translation"].vec3();
    return t;
}

Light read_light(const JsonNode& l, const glm::dvec3& anchor) {
    std::string type = (l.raw().is_object() && l.has("type")) ? l["type"].one_of({"distant", "point"}) : "";
    Light light;
    if (type == "point") {
        l.object({"type", "position", "intensity", "colour"});
        light.kind = Light::Kind::Point;
        glm::dvec3 position = l["position"].vec3() - anchor;
        light.position = {l["position"].single(position.x), l["position"].single(position.y),
                          l["position"].single(position.z)};
    } else {
        l.object({"type", "direction", "intensity", "colour"});
        l["type"];  // reports the missing type
        light.direction = glm::vec3(l["direction"].axis());
    }
    light.intensity = l["intensity"].single(l["intensity"].non_negative());
    if (l.has("colour")) light.colour = l["colour"].colour();
    return light;
}

Region region_fields(const JsonNode& r, std::vector<const char*> extra, double anchor_y) {
    std::string kind = (r.raw().is_object() && r.has("kind")) ? r["kind"].one_of({"warped", "scaling", "rotating"}) : "";
    auto allowed = [&](std::vector<const char*> fields) {
        fields.insert(fields.end(), {"name", "kind"});
        fields.insert(fields.end(), extra.begin(), extra.end());
        return fields;
    };
    Region region{};
    if (kind == "scaling") {
        r.object(allowed({"axis", "final_size", "length", "ceiling"}));
        region.kind = Region::Kind::Scaling;
        region.scaling = {r["axis"].axis(), r["final_size"].positive(), r["length"].positive(),
                          r["ceiling"].number() - anchor_y};
    } else if (kind == "rotating") {
        r.object(allowed({"axis", "angle_deg", "body_axis", "length"}));
        region.kind = Region::Kind::Rotating;
        region.rotating = {r["axis"].axis(), r["angle_deg"].number(), r["body_axis"].axis(), r["length"].positive()};
    } else {
        r.object(allowed({"axis", "mode", "intensity"}));
        r["kind"];  // reports the missing kind
        region.kind = Region::Kind::Warped;
        bool compressed = r["mode"].one_of({"compressed", "stretched"}) == "compressed";
        double intensity = r["intensity"].positive();
        if (!compressed && intensity >= 1)
            r["intensity"].fail("expected a stretched intensity below 1 (1 would be an endless tunnel)");
        region.warped = {r["axis"].axis(), intensity, compressed};
    }
    region.name = r.has("name") ? r["name"].string() : kind + " region ";
    return region;
}

nlohmann::json nested_at_dots(const nlohmann::json& flat, const JsonNode& where) {
    json nested = json::object();
    for (const auto& item : flat.items()) {
        json* target = &nested;
        std::string key = item.key();
        for (std::size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1)) {
            json& inner = (*target)[key.substr(0, dot)];
            if (inner.is_null()) inner = json::object();
            if (!inner.is_object()) where.fail("'" + item.key() + "' and '" + key.substr(0, dot) + "' both set one field");
            target = &inner;
        }
        if (target->contains(key)) where.fail("'" + item.key() + "' is given twice");
        (*target)[key] = item.value();
    }
    return nested;
}

}  // namespace bolyai
