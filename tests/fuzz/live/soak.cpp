// The soak under churn (`make soak`, tests/fuzz/README.md): for ten minutes viewers join, switch
// their room's scene, stall and leave around a few that stay the whole time, against one
// `bolyai serve`. Every tenth of the run or so a row of figures is printed; at the end the bounds
// are checked: resident memory flat after the first minute (under 5% growth), no file
// descriptor or thread growth, and every well-behaved viewer served throughout (a frame within
// --max-wait seconds whenever it was connected and reading). Exits 1 when a bound is broken.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/http_client.h"
#include "messages.h"
#include "scene_warmup.h"
#include "server_under_test.h"
#include "well_behaved_viewer.h"

namespace bolyai::live {
namespace {

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
Clock::duration after(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

struct Options {
    std::string server, scenes = "scenes", web = "web/dist";
    std::uint64_t seed = 0;
    double seconds = 600;
    int steady = 3, max_churners = 8;
    double sample_seconds = 30, max_wait_seconds = 5, max_growth_percent = 5, first_minute = 60;
};

const std::vector<std::string> kRooms = {"soak-a", "soak-b", "soak-c"};

// How one viewer that came and went was served.
struct Service {
    double seconds = 0;  // connected
    int frames = 0;
    double longest_wait = 0;
};

struct Sample {
    double at = 0;  // seconds into the soak
    int viewers = -1;
    double frames_per_second = 0, worst_wait = 0;
    ProcessFigures figures;
};

int viewers_of(int port) {
    std::string response = http_get(port, "/healthz");
    auto body = response.find("\r\n\r\n");
    auto health = nlohmann::json::parse(body == std::string::npos ? "" : response.substr(body + 4), nullptr, false);
    return health.is_object() ? health.value("viewers", -1) : -1;
}

class Soak {
public:
    explicit Soak(Options options) : options_(std::move(options)), rng_(options_.seed) {}
    int run();

private:
    std::vector<Connection*> connections() {
        std::vector<Connection*> all;
        for (auto& v : steady_) all.push_back(&v->connection());
        for (auto& v : churners_) all.push_back(&v->connection());
        return all;
    }
    void pump_once(Clock::time_point now);
    void churn(Clock::time_point now);
    void sample(Clock::time_point now);
    void print_row(const Sample& s);
    // A churner goes (it left, or the server dropped it): its service is kept for the summary.
    void retire(const WellBehavedViewer& v, Clock::time_point now) {
        frames_of_gone_ += v.frames();
        retired_.push_back(Service{seconds(now - v.started_at()), v.frames(), v.longest_wait_seconds()});
        overdue_.erase(&v);
    }
    void print_service(Clock::time_point now);
    void violation(const std::string& what) {
        if (violations_.size() < 20) std::printf("  ! %s\n", what.c_str());
        violations_.push_back(what);
    }
    std::string next_source() { return "127.0.5." + std::to_string(1 + (sources_++ % 250)); }

    Options options_;
    Rng rng_;
    std::unique_ptr<ServerUnderTest> server_;
    std::vector<std::unique_ptr<WellBehavedViewer>> steady_, churners_;
    std::vector<std::string> catalog_;
    std::vector<Sample> samples_;
    std::vector<Service> retired_;
    std::vector<std::string> violations_;
    std::set<const WellBehavedViewer*> overdue_;  // waiting beyond the bound now
    std::set<const WellBehavedViewer*> lost_;     // steady viewers the server dropped
    Clock::time_point started_, next_event_, next_sample_, next_check_;
    long frames_of_gone_ = 0, last_frames_total_ = 0;
    double interval_worst_wait_ = 0, worst_wait_ = 0;
    int joined_ = 0, left_ = 0, stalls_ = 0, selects_ = 0, sources_ = 0;
};

void Soak::pump_once(Clock::time_point now) {
    pump(connections(), 5);
    for (auto& v : steady_) v->step(now);
    for (auto& v : churners_) v->step(now);
    if (now < next_check_) return;
    next_check_ = now + after(0.2);
    if (!server_->alive()) return;
    auto watch = [&](WellBehavedViewer& v) {
        if (v.lost()) {
            if (lost_.insert(&v).second) violation(v.describe());
            return false;
        }
        double wait = v.waiting_seconds(now);
        interval_worst_wait_ = std::max(interval_worst_wait_, wait);
        // Counted once per wait, when it crosses the bound.
        if (wait <= options_.max_wait_seconds) {
            overdue_.erase(&v);
        } else if (overdue_.insert(&v).second) {
            violation("waited over " + std::to_string(int(options_.max_wait_seconds)) + " s for a frame: " + v.describe());
        }
        return true;
    };
    for (auto& v : steady_) watch(*v);
    std::erase_if(churners_, [&](std::unique_ptr<WellBehavedViewer>& v) {
        if (watch(*v)) return false;
        retire(*v, now);
        return true;
    });
}

void Soak::churn(Clock::time_point now) {
    if (now < next_event_) return;
    next_event_ = now + after(rng_.uniform(0.3, 2.5));
    auto any_churner = [&]() -> WellBehavedViewer* {
        if (churners_.empty()) return nullptr;
        return churners_[std::size_t(rng_.between(0, (long long)churners_.size() - 1))].get();
    };
    switch (rng_.between(0, 5)) {
        case 0:
        case 1:
            if (int(churners_.size()) < options_.max_churners) {
                static const std::vector<std::pair<int, int>> sizes = {{320, 240}, {480, 360}, {640, 480}, {160, 120}};
                auto size = rng_.pick(sizes);
                std::string room = rng_.chance(0.8) ? rng_.pick(kRooms) : "churn-" + std::to_string(joined_);
                churners_.push_back(std::make_unique<WellBehavedViewer>(
                    server_->port(), ViewerSpec{next_source(), room, size.first, size.second, 20,
                                                rng_.chance(0.3) ? rng_.pick(catalog_) : ""}));
                ++joined_;
            }
            break;
        case 2:
            if (auto* v = any_churner()) {
                v->select_scene(rng_.pick(catalog_));
                ++selects_;
            }
            break;
        case 3:
            if (auto* v = any_churner(); v && !v->stalled(now)) {
                v->stall_until(now + after(rng_.uniform(2, 15)));
                ++stalls_;
            }
            break;
        case 4:
            if (auto* v = any_churner()) {
                retire(*v, now);
                if (rng_.chance(0.7))
                    v->leave();
                else
                    v->connection().close(true);  // a crashed tab
                std::erase_if(churners_, [&](auto& c) { return c.get() == v; });
                ++left_;
            }
            break;
        default: break;  // a quiet moment
    }
}

void Soak::sample(Clock::time_point now) {
    if (now < next_sample_) return;
    next_sample_ = now + after(options_.sample_seconds);
    Sample s;
    s.at = seconds(now - started_);
    s.figures = server_->figures();
    s.viewers = viewers_of(server_->port());
    long total = frames_of_gone_;
    for (auto& v : steady_) total += v->frames();
    for (auto& v : churners_) total += v->frames();
    // The first row, at the start, has no interval behind it.
    s.frames_per_second = samples_.empty() ? 0 : double(total - last_frames_total_) / (s.at - samples_.back().at);
    last_frames_total_ = total;
    s.worst_wait = interval_worst_wait_;
    worst_wait_ = std::max(worst_wait_, interval_worst_wait_);
    interval_worst_wait_ = 0;
    samples_.push_back(s);
    print_row(s);
}

void Soak::print_row(const Sample& s) {
    const Sample* reference = nullptr;
    for (auto& r : samples_)
        if (r.at >= options_.first_minute) {
            reference = &r;
            break;
        }
    char growth[32] = "     -";
    if (reference && reference->figures.resident_kib > 0 && s.at > reference->at)
        std::snprintf(growth, sizeof growth, "%+6.2f%%",
                      100.0 * double(s.figures.resident_kib - reference->figures.resident_kib) / double(reference->figures.resident_kib));
    std::printf("  %2d:%02d  %7d  %8.1f  %8.2f s  %6ld MiB  %s  %5d  %7d\n", int(s.at) / 60, int(s.at) % 60, s.viewers,
                s.frames_per_second, s.worst_wait, s.figures.resident_kib / 1024, growth, s.figures.open_fds, s.figures.threads);
    std::fflush(stdout);
}

// Each steady viewer's frames, rate and longest wait; the churners' spread of the same.
void Soak::print_service(Clock::time_point end) {
    for (auto& v : steady_) {
        double connected = seconds(end - v->started_at());
        std::printf("  steady %s: %d frames in %.0f s (%.1f/s), longest wait %.2f s\n", v->spec().source.c_str(), v->frames(),
                    connected, v->frames() / connected, v->longest_wait_seconds());
    }
    std::vector<double> rates;
    double longest = 0;
    for (auto& s : retired_) {
        longest = std::max(longest, s.longest_wait);
        if (s.seconds >= 10) rates.push_back(s.frames / s.seconds);  // shorter visits say little about a rate
    }
    std::sort(rates.begin(), rates.end());
    if (rates.empty()) {
        std::printf("  churners: %zu, none stayed 10 s; longest wait %.2f s\n", retired_.size(), longest);
        return;
    }
    std::printf("  churners: %zu; of the %zu that stayed 10 s or more, frames/s (stalls included) lowest %.1f, median %.1f, "
                "highest %.1f; longest wait %.2f s\n",
                retired_.size(), rates.size(), rates.front(), rates[rates.size() / 2], rates.back(), longest);
}

int Soak::run() {
    std::printf("soak: seed %llu, %.0f s, %d steady viewers and up to %d joining and leaving\n",
                (unsigned long long)options_.seed, options_.seconds, options_.steady, options_.max_churners);
    std::string log = "/tmp/bolyai-soak-" + std::to_string(getpid()) + ".log";
    server_ = std::make_unique<ServerUnderTest>(options_.server, std::vector<std::string>{"--scenes", options_.scenes, "--web", options_.web}, log);
    if (!server_->ready()) {
        std::fprintf(stderr, "soak: the server did not come up (%s):\n%s", server_->how_it_ended().c_str(), server_->log_tail(30).c_str());
        return 2;
    }
    // Every scene loaded first (scene_warmup.h): the soak measures the server, not its cache filling.
    {
        WellBehavedViewer probe(server_->port(), ViewerSpec{"127.0.0.2", "catalog", 64, 48, 1, ""});
        auto deadline = Clock::now() + after(60);
        while (probe.catalog().empty() && Clock::now() < deadline && !probe.connection().closed()) {
            pump({&probe.connection()}, 20);
            probe.step(Clock::now());
        }
        catalog_ = probe.catalog();
        probe.leave();
    }
    if (catalog_.empty()) {
        std::fprintf(stderr, "soak: no scene catalog from the server\n");
        return 2;
    }
    SceneWarmup warmup(server_->port(), "127.0.0.3", catalog_);
    while (!warmup.step(Clock::now())) {
        if (warmup.loading_seconds(Clock::now()) > 120 || !server_->alive()) {
            std::fprintf(stderr, "soak: scene %s did not load (%s)\n", warmup.loading().c_str(), server_->how_it_ended().c_str());
            return 2;
        }
        pump({&warmup.viewer().connection()}, 20);
    }
    warmup.viewer().leave();
    for (int i = 0; i < options_.steady; ++i)
        steady_.push_back(std::make_unique<WellBehavedViewer>(server_->port(), ViewerSpec{"127.0.0." + std::to_string(10 + i),
                                                                                          kRooms[std::size_t(i) % kRooms.size()], 320, 240, 20, ""}));
    auto warm_until = Clock::now() + after(5);
    while (Clock::now() < warm_until) pump_once(Clock::now());

    started_ = next_sample_ = next_event_ = Clock::now();
    std::printf("\n   time  viewers  frames/s  worst wait  resident  vs %d:%02d    fds  threads\n", int(options_.first_minute) / 60,
                int(options_.first_minute) % 60);
    const auto start_figures = server_->figures();
    auto end = started_ + after(options_.seconds);
    while (Clock::now() < end && server_->alive()) {
        auto now = Clock::now();
        pump_once(now);
        churn(now);
        sample(now);
    }
    if (!server_->alive()) violation("the server ended (" + server_->how_it_ended() + "):\n" + server_->log_tail(20));
    sample(next_sample_ = Clock::now());

    // The churners go; the steady viewers stay, as at the start: the same descriptors and threads.
    const auto churn_end = Clock::now();
    for (auto& v : churners_) {
        retire(*v, churn_end);
        v->leave();
    }
    churners_.clear();
    auto settle_until = Clock::now() + after(10);
    ProcessFigures end_figures = server_->figures();
    while (Clock::now() < settle_until && server_->alive()) {
        pump_once(Clock::now());
        end_figures = server_->figures();
        if (end_figures.open_fds <= start_figures.open_fds && end_figures.threads <= start_figures.threads) break;
    }
    for (auto& v : steady_) v->leave();
    server_->stop(20);

    // ---- the bounds ----
    const Sample* reference = nullptr;
    long later_peak = 0;
    for (auto& s : samples_) {
        if (!reference && s.at >= options_.first_minute) reference = &s;
        else if (reference) later_peak = std::max(later_peak, s.figures.resident_kib);
    }
    std::printf("\nsoak: %d viewers joined, %d left, %d stalls, %d scene selects; %ld frames\n", joined_, left_, stalls_,
                selects_, last_frames_total_);
    if (reference && later_peak > 0) {
        double growth = 100.0 * double(later_peak - reference->figures.resident_kib) / double(reference->figures.resident_kib);
        std::printf("  resident memory: %.1f MiB at the start, %.1f MiB at %d:%02d, at most %.1f MiB after (%+.2f%%, bound %.0f%%), "
                    "%.1f MiB at the end\n",
                    start_figures.resident_kib / 1024.0, reference->figures.resident_kib / 1024.0, int(reference->at) / 60,
                    int(reference->at) % 60, later_peak / 1024.0, growth, options_.max_growth_percent,
                    samples_.back().figures.resident_kib / 1024.0);
        if (growth >= options_.max_growth_percent) violation("resident memory grew " + std::to_string(growth) + "% after the first minute");
    } else {
        std::printf("  resident memory: the soak was too short to compare with its first minute\n");
    }
    std::printf("  file descriptors: %d at the start, %d at the end (steady viewers only both times)\n", start_figures.open_fds,
                end_figures.open_fds);
    std::printf("  threads: %d at the start, %d at the end\n", start_figures.threads, end_figures.threads);
    std::printf("  longest wait for a frame of a connected, reading viewer: %.2f s (bound %.0f s)\n", worst_wait_,
                options_.max_wait_seconds);
    print_service(churn_end);
    if (end_figures.open_fds > start_figures.open_fds)
        violation("file descriptors grew from " + std::to_string(start_figures.open_fds) + " to " + std::to_string(end_figures.open_fds));
    if (end_figures.threads > start_figures.threads)
        violation("threads grew from " + std::to_string(start_figures.threads) + " to " + std::to_string(end_figures.threads));
    if (auto report = server_->first_report()) violation("the server reported:\n" + *report);
    if (violations_.empty()) {
        std::printf("soak: passed\n");
        return 0;
    }
    std::printf("soak: FAILED, %zu bounds broken (seed %llu); the first: %s\n", violations_.size(),
                (unsigned long long)options_.seed, violations_.front().c_str());
    return 1;
}

}  // namespace
}  // namespace bolyai::live

int main(int argc, char** argv) {
    bolyai::live::Options options;
    CLI::App app{"The soak under churn: viewers join, switch scenes, stall and leave for a while (tests/fuzz/README.md)"};
    app.add_option("--server", options.server, "The bolyai binary to serve")->required();
    app.add_option("--scenes", options.scenes, "Scene folder for the server")->capture_default_str();
    app.add_option("--web", options.web, "The built client for the server")->capture_default_str();
    auto* seed = app.add_option("--seed", options.seed, "Seed of the churn (default: from the clock)");
    app.add_option("--seconds", options.seconds, "How long the churn goes on")->check(CLI::Range(10.0, 86400.0))->capture_default_str();
    app.add_option("--steady", options.steady, "Viewers that stay throughout")->check(CLI::Range(1, 16))->capture_default_str();
    app.add_option("--churners", options.max_churners, "Most viewers coming and going at once")->check(CLI::Range(0, 64))->capture_default_str();
    app.add_option("--sample", options.sample_seconds, "Seconds between rows of figures")->check(CLI::Range(1.0, 600.0))->capture_default_str();
    app.add_option("--max-wait", options.max_wait_seconds, "Longest a connected, reading viewer may wait for a frame (s)")->capture_default_str();
    app.add_option("--max-growth", options.max_growth_percent, "Resident memory growth after the first minute (%)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    if (!*seed) options.seed = std::uint64_t(std::chrono::system_clock::now().time_since_epoch().count()) % 1000000000ull;
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    return bolyai::live::Soak(options).run();
}
