// Event files for `bolyai simulate`: the README's own example, and what is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/input.h"

namespace bolyai {
namespace {

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;

std::filesystem::path write_file(const std::string& name, const std::string& text) {
    const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
    std::ofstream(path) << text;
    return path;
}

// The code block after the README's "Input events for `simulate`".
std::string readme_example() {
    std::ifstream file(kSource / "README.md");
    std::stringstream text;
    text << file.rdbuf();
    const std::string readme = text.str();
    const std::size_t section = readme.find("Input events for `simulate`");
    EXPECT_NE(section, std::string::npos) << "the README no longer introduces the event format";
    const std::size_t open = readme.find("```\n", section), close = readme.find("```\n", open + 4);
    EXPECT_NE(close, std::string::npos);
    return readme.substr(open + 4, close - open - 4);
}

TEST(InputEvents, TheReadmesExampleParses) {
    const std::filesystem::path file = write_file("bolyai-readme-events.jsonl", readme_example());
    auto events = read_input_events(file);
    ASSERT_TRUE(events.ok()) << events.error();
    ASSERT_EQ(events->size(), 4u);
    const auto& e = events.value();
    EXPECT_EQ(e[0].type, InputEvent::Type::Key);
    EXPECT_EQ(e[0].key, 'w');
    EXPECT_TRUE(e[0].down);
    EXPECT_EQ(e[1].type, InputEvent::Type::Mouse);
    EXPECT_DOUBLE_EQ(e[1].time, 1.2);
    EXPECT_DOUBLE_EQ(e[1].dx, 120);
    EXPECT_DOUBLE_EQ(e[1].dy, -30);
    EXPECT_EQ(e[2].type, InputEvent::Type::Mode);
    EXPECT_EQ(e[2].mode, MoveMode::Fly);
    EXPECT_EQ(e[3].type, InputEvent::Type::Reset);
    EXPECT_DOUBLE_EQ(e[3].time, 3.5);
    std::filesystem::remove(file);
}

// Refused with the file, the line and the field, as scene files are.
TEST(InputEvents, UnknownFieldsAndBadValuesAreRefusedWithFileAndLine) {
    struct Case {
        const char* line;
        const char* message;
    };
    const Case cases[] = {
        {R"({"t": 0.5, "type": "key", "key": "w", "down": true, "speed": 2})",
         ":2: at /: unknown field 'speed'; expected one of: t, type, key, down"},
        {R"({"t": 0.5, "type": "mouse", "dx": 1, "dy": 2, "down": true})",
         ":2: at /: unknown field 'down'; expected one of: t, type, dx, dy"},
        {R"({"t": 0.5, "type": "reset", "mode": "fly"})", ":2: at /: unknown field 'mode'; expected one of: t, type"},
        // A '#' in a string is no comment.
        {R"({"t": 0.5, "type": "key", "key": "#", "down": true})", ":2: at /key: expected one of 'w', 'a', 's', 'd', got '#'"},
        {R"({"t": -1, "type": "reset"})", ":2: at /t: expected a number of at least 0, got -1"},
        {R"({"type": "reset"})", ":2: at /: missing required field 't'"},
        {R"({"t": 1, "type": "jump"})", ":2: at /type: expected one of 'key', 'mouse', 'mode', 'reset', got 'jump'"},
        {R"([1, 2])", ":2: at /: expected an object, got [1,2]"},
        {R"({"t": 1, "type": "reset"} {"t": 2, "type": "reset"})", ":2: expected one JSON object"},
        {R"({"t": 0.1, "type": "reset"})", ":2: expected events in time order"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.line);
        const std::filesystem::path file =
            write_file("bolyai-bad-events.jsonl", std::string("{\"t\": 0.2, \"type\": \"reset\"}  # fine\n") + c.line + "\n");
        auto events = read_input_events(file);
        ASSERT_FALSE(events.ok());
        EXPECT_EQ(events.error().rfind(file.string() + c.message, 0), 0u) << events.error();
        std::filesystem::remove(file);
    }
}

}  // namespace
}  // namespace bolyai
