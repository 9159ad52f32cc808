// The loaders under test read files by path, so the fuzz inputs are written to a directory of
// this process's own (removed at exit) and read back from there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace bolyai::fuzz {

// A fresh directory for this process, created on first use.
const std::filesystem::path& scratch_dir();
// Writes the bytes to scratch_dir()/name and returns that path.
std::filesystem::path write_scratch(const std::string& name, std::string_view bytes);

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

}  // namespace bolyai::fuzz
