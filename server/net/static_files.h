// The built client, served read-only: only regular files under one folder, looked up from a
// URL path that is decoded once and refused if any segment could climb out.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace bolyai {

struct StaticFile {
    std::string content;
    std::string content_type;
};

class StaticFiles {
public:
    explicit StaticFiles(std::filesystem::path root);

    // "/" serves index.html. Returns nothing for anything outside the root, any ".." or "."
    // segment (also when percent-encoded, or encoded twice), backslashes, NUL, or a missing file.
    std::optional<StaticFile> get(std::string_view url_path) const;
    const std::filesystem::path& root() const { return root_; }

private:
    std::filesystem::path root_;
};

// Decodes %XX escapes once; nothing on a malformed escape.
std::optional<std::string> percent_decode(std::string_view text);

}  // namespace bolyai
