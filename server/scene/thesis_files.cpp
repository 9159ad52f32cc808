#include "scene/thesis_files.h"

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

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using Tokens = std::vector<std::string>;

Error at_line(const std::string& source, int line, const std::string& what) {
    return Error{source + ":" + std::to_string(line) + ": " + what};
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

std::string format_number(double value) {
    char buffer[32];  // the longest shortest-round-trip double is 24 characters
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

}  // namespace

Error cannot_open(const std::filesystem::path& path) {
    std::error_code ignored;
    return Error{path.string() + (fs::exists(path, ignored) ? ": cannot read the file" : ": no such file")};
}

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

}  // namespace bolyai
