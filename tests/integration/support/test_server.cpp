#include "support/test_server.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>

namespace bolyai::testing {

namespace {

// The binary built with these tests, or another one named by BOLYAI_TEST_SERVER (to see a test
// fail against the code before its fix, e.g. /work/team/bolyai-baseline).
std::string server_binary() {
    const char* other = std::getenv("BOLYAI_TEST_SERVER");
    return other && *other ? other : BOLYAI_BINARY;
}

}  // namespace

TestServer::TestServer(std::vector<std::string> extra)
    : port_(free_loopback_port()),
      web_(std::filesystem::temp_directory_path() / ("bolyai-web-" + std::to_string(port_))),
      secret_(web_.parent_path() / ("bolyai-secret-" + std::to_string(port_))),
      process_(std::make_unique<ServerProcess>(server_binary(), port_, arguments(std::move(extra)))) {}

TestServer::~TestServer() {
    process_.reset();
    std::filesystem::remove_all(web_);
    std::filesystem::remove(secret_);
}

std::vector<std::string> TestServer::arguments(std::vector<std::string> extra) const {
    std::filesystem::create_directories(web_ / "assets");
    std::ofstream(web_ / "index.html") << "<!doctype html><title>Bolyai test client</title>";
    std::string script = "console.log('app');\n";
    script.resize(kScriptBytes, ' ');
    std::ofstream(web_ / "assets" / "app.js") << script;
    std::ofstream(secret_) << "secret";
    std::vector<std::string> args = {"--scenes", std::string(BOLYAI_SOURCE_DIR) + "/scenes", "--web", web_.string()};
    if (std::find(extra.begin(), extra.end(), "--max-width") == extra.end())
        args.insert(args.end(), {"--max-width", "320", "--max-height", "240"});
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

}  // namespace bolyai::testing
