// The deployment files agree with the server: every BOLYAI_* variable `bolyai serve` reads is in
// the README, and docker-compose.yml and the Dockerfile set no variable nobody reads.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <set>

namespace bolyai {
namespace {

std::string read_text(const std::string& relative) {
    std::ifstream file(std::string(BOLYAI_SOURCE_DIR) + "/" + relative);
    return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

std::set<std::string> matches(const std::string& text, const std::regex& pattern, int group) {
    std::set<std::string> found;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator(); ++it)
        found.insert((*it)[group].str());
    return found;
}

std::set<std::string> serve_variables() {
    std::string help;
    FILE* pipe = popen((std::string(BOLYAI_BINARY) + " serve --help").c_str(), "r");
    char buffer[4096];
    for (std::size_t n; pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) help.append(buffer, n);
    if (pipe) pclose(pipe);
    return matches(help, std::regex(R"(Env:(BOLYAI_[A-Z_]+))"), 1);
}

// Read by the proxy image's command (Dockerfile), not by the server.
const std::set<std::string> kProxyVariables = {"BOLYAI_UPSTREAMS", "BOLYAI_PROXY_PORT"};

TEST(Deploy, EveryServerVariableIsDocumented) {
    std::set<std::string> variables = serve_variables();
    ASSERT_GT(variables.size(), 15u) << "bolyai serve --help lists no Env: names";
    std::string readme = read_text("README.md");
    for (const auto& variable : variables) EXPECT_NE(readme.find("`" + variable), std::string::npos) << variable;
    for (const auto& variable : kProxyVariables) EXPECT_NE(readme.find("`" + variable), std::string::npos) << variable;
}

TEST(Deploy, ContainersSetOnlyVariablesSomethingReads) {
    std::set<std::string> known = serve_variables();
    known.insert(kProxyVariables.begin(), kProxyVariables.end());
    const std::regex variable(R"(\b(BOLYAI_[A-Z_]+))");
    for (const char* file : {"docker-compose.yml", "Dockerfile"}) {
        std::set<std::string> used = matches(read_text(file), variable, 1);
        EXPECT_FALSE(used.empty()) << file;
        for (const auto& name : used) EXPECT_TRUE(known.contains(name)) << file << " sets " << name << ", which nothing reads";
    }
}

}  // namespace
}  // namespace bolyai
