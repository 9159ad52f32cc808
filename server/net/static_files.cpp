#include "net/static_files.h"

#include <fstream>
#include <sstream>

namespace bolyai {
namespace {

std::string content_type_of(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    if (extension == ".html") return "text/html; charset=utf-8";
    if (extension == ".js") return "text/javascript; charset=utf-8";
    if (extension == ".css") return "text/css; charset=utf-8";
    if (extension == ".json") return "application/json";
    if (extension == ".svg") return "image/svg+xml";
    if (extension == ".png") return "image/png";
    if (extension == ".jpg" || extension == ".jpeg") return "image/jpeg";
    if (extension == ".ico") return "image/x-icon";
    if (extension == ".wasm") return "application/wasm";
    return "application/octet-stream";
}

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

std::optional<std::string> percent_decode(std::string_view text) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            out += text[i];
            continue;
        }
        if (i + 2 >= text.size()) return std::nullopt;
        int high = hex_value(text[i + 1]), low = hex_value(text[i + 2]);
        if (high < 0 || low < 0) return std::nullopt;
        out += char(high * 16 + low);
        i += 2;
    }
    return out;
}

StaticFiles::StaticFiles(std::filesystem::path root) : root_(std::filesystem::weakly_canonical(root)) {}

std::optional<StaticFile> StaticFiles::get(std::string_view url_path) const {
    auto query = url_path.find_first_of("?#");
    if (query != std::string_view::npos) url_path = url_path.substr(0, query);
    auto decoded = percent_decode(url_path);
    if (!decoded || decoded->empty() || (*decoded)[0] != '/') return std::nullopt;
    // A '%' left after decoding means an escape was encoded twice: refuse rather than guess.
    if (decoded->find_first_of(std::string("\\%\0", 3)) != std::string::npos) return std::nullopt;
    std::string relative = decoded->substr(1);
    if (relative.empty() || relative.back() == '/') relative += "index.html";
    std::filesystem::path path;
    std::istringstream segments(relative);
    for (std::string segment; std::getline(segments, segment, '/');) {
        if (segment.empty() || segment == "." || segment == "..") return std::nullopt;
        path /= segment;
    }
    std::filesystem::path full = root_ / path;
    std::error_code error;
    // Symbolic links could lead out: the resolved file must still lie under the root.
    std::filesystem::path resolved = std::filesystem::weakly_canonical(full, error);
    if (error || !std::filesystem::is_regular_file(resolved, error)) return std::nullopt;
    auto [root_end, unused] = std::mismatch(root_.begin(), root_.end(), resolved.begin(), resolved.end());
    if (root_end != root_.end()) return std::nullopt;
    std::ifstream file(resolved, std::ios::binary);
    if (!file) return std::nullopt;
    std::ostringstream content;
    content << file.rdbuf();
    return StaticFile{content.str(), content_type_of(resolved)};
}

}  // namespace bolyai
