// The live fuzzer (tests/fuzz/README.md, "The live server"): many clients send random sequences of
// valid, mutated and out-of-order messages, junk frames, bad closes, half-open sockets and slow
// reads to a running `bolyai serve` (built with AddressSanitizer and UndefinedBehaviorSanitizer),
// while the invariants are checked every fifth of a second: the process lives and has written no
// sanitizer report, a well-behaved witness viewer keeps getting frames, resident memory stays
// within its budget, a new viewer is still let in. One seed gives one sequence of actions: the
// seed is printed at the start, and a failure prints the command that replays it.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/http_client.h"
#include "connection.h"
#include "messages.h"
#include "net/protocol.h"
#include "scene_warmup.h"
#include "server_under_test.h"
#include "well_behaved_viewer.h"

namespace bolyai::live {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
Clock::duration after(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

struct Options {
    std::string server, scenes = "scenes", web = "web/dist", vectors = "protocol/vectors/client_messages.json";
    std::uint64_t seed = 0;
    double seconds = 60;
    int slots = 16;
    double actions_per_second = 250;
    std::vector<std::string> skip, only;
    double max_wait_seconds = 20;
    long memory_budget_mib = 384;
    std::string trace, server_log;
};

// ---- what a run can do ----
struct Kind {
    const char* name;
    int weight;  // in the random draw
};
// The weights favour what reaches deep into the server (valid messages in odd orders, mutations
// of them) over what the first check at the door turns away.
const std::vector<Kind> kKinds = {
    {"connect", 15},       {"hello", 15},        {"hello_bad_version", 2}, {"join", 30},        {"rejoin", 10},
    {"view", 25},          {"large_view", 4},    {"input", 150},           {"input_out_of_order", 15},
    {"shading", 15},       {"reset", 15},        {"select_scene", 20},     {"select_burst", 2}, {"ack", 20},
    {"ack_bogus", 10},     {"mutated", 60},      {"vector_invalid", 15},   {"text_junk", 12},   {"deep_nesting", 3},
    {"binary_junk", 8},    {"oversize", 3},      {"huge", 1},              {"fragmented", 12},  {"bad_framing", 10},
    {"ping", 10},          {"ping_flood", 2},    {"pong", 4},              {"flood", 3},        {"close_clean", 5},
    {"close_bad_code", 4}, {"close_abrupt", 6},  {"half_close", 3},        {"stall_read", 8},   {"http_get", 10},
    {"http_junk", 6},      {"http_pipeline", 2}, {"half_open_http", 4},    {"bad_upgrade", 6},  {"slot_hog", 1},
    {"select_race", 1},
};
// A gentle connection (chosen at connect, most are) turns most of these into valid messages, so
// that it lives long enough to stream: frames in flight, acks, scene switches under a render.
const std::set<std::string> kHostileKinds = {
    "connect", "hello_bad_version", "ack_bogus", "mutated", "vector_invalid", "text_junk", "deep_nesting",
    "binary_junk", "oversize", "huge", "fragmented", "bad_framing", "ping_flood", "pong", "flood",
    "close_clean", "close_bad_code", "close_abrupt", "half_close"};
const std::vector<std::string> kGentleKinds = {"input", "input", "input", "view", "join", "select_scene", "ack", "shading", "reset"};
// Not drawn: the second witness (a viewer at a high frame rate), on unless left out.
const std::string kFastWitness = "fast_witness";

// The rooms fuzz clients meet in; the witness's among them, so that their input reaches it.
const std::vector<std::string> kRooms = {"a", "b", "c", "witness"};
constexpr const char* kWitnessRoom = "witness";
// The protocol's limit on viewers (ServerConfig::max_viewers), for the admission check.
constexpr int kMaxViewers = 128;
// The server closes a connection that has joined no room this long after opening
// (StreamServer::kJoinDeadlineSeconds); until then it rightly counts as a viewer when the fuzzer
// judges whether the server is full. One that still holds its socket after the slack is a failure.
constexpr double kJoinDeadlineSeconds = 10;
constexpr double kJoinDeadlineSlackSeconds = 5;
// Sockets without hello open at once: beyond the server's maximum of viewers, were they never closed.
constexpr int kMaxHogs = 130;
// Longer than the slowest scene load takes under the sanitizers.
constexpr double kSlowLoadSeconds = 180;

struct Slot {
    int index = 0;
    std::string source;
    std::unique_ptr<Connection> ws;
    std::string url_room;
    std::set<std::string> joined;  // on this connection
    bool acks = true, gentle = false;
    MessageContext context;
    Clock::time_point stalled_until{};
    long long view_pixels = 0;  // of the last view asked
};

// A connection the fuzzer opens beside the slots and lets go of later (HTTP, half-open, hogs).
struct Transient {
    std::unique_ptr<Connection> connection;
    Clock::time_point until;
    bool hog = false;
    Clock::time_point next_ping{};
};

struct Failure {
    std::string what;
};

class FuzzRun {
public:
    FuzzRun(Options options, std::vector<std::string> argv) : options_(std::move(options)), argv_(std::move(argv)) {}

    int run();

private:
    // An action kind, or the fast witness (which --only leaves on).
    bool enabled(const std::string& kind) const {
        if (!options_.only.empty() && kind != kFastWitness &&
            std::find(options_.only.begin(), options_.only.end(), kind) == options_.only.end())
            return false;
        return std::find(options_.skip.begin(), options_.skip.end(), kind) == options_.skip.end();
    }

    // ---- the loop ----
    std::vector<Connection*> connections();
    void pump_once(int timeout_ms);
    void wait_for(const std::function<bool()>& done, double timeout_seconds, const std::string& what);
    void check(Clock::time_point now);
    void check_reports(bool at_exit);
    [[noreturn]] void fail(const std::string& what) { throw Failure{what}; }

    // ---- phases ----
    void start_witnesses();
    void race_probe(const std::string& slow, const std::string& fast);
    void preload_scenes();
    void fuzz();
    void wind_down();

    // ---- actions ----
    void act(std::uint64_t step, Slot& slot, const Kind& kind, std::uint64_t parameter);
    std::string action(Slot& slot, const std::string& kind, Rng& rng);
    Connection& ws_of(Slot& slot, Rng& rng);
    std::string open_ws(Slot& slot, Rng& rng, bool preamble);
    void send(Slot& slot, const json& message) { slot.ws->send_text(message.dump()); }
    std::string pick_room(Slot& slot, Rng& rng, bool rejoin);
    Transient& transient(double hold_seconds, const std::string& source = "");
    void handle_slot_messages(Slot& slot);
    void admission_probe(Clock::time_point now);

    // ---- reports ----
    std::string replay_command() const;
    void print_summary(const std::string& verdict);

    Options options_;
    std::vector<std::string> argv_;
    std::unique_ptr<ServerUnderTest> server_;
    std::unique_ptr<WellBehavedViewer> witness_, fast_witness_;
    std::vector<std::unique_ptr<WellBehavedViewer>> probes_;  // of the select race, while it runs
    std::unique_ptr<SceneWarmup> warmup_;
    std::vector<Slot> slots_;
    std::deque<Transient> transients_;
    std::unique_ptr<Connection> admission_;
    Clock::time_point admission_sent_{}, next_admission_{};
    int admissions_ = 0;
    std::vector<std::string> catalog_, script_paths_;
    std::vector<json> vector_valid_;
    std::vector<std::string> vector_invalid_;
    int hogs_ = 0, hogs_opened_ = 0;  // open now, and in all
    ProcessFigures baseline_;
    long peak_kib_ = 0;
    std::map<std::string, long> kind_counts_, error_counts_, close_counts_;
    long frames_to_fuzz_ = 0, steps_ = 0, connections_opened_ = 0;
    std::deque<std::string> recent_;  // the last actions, for a failure report
    std::ofstream trace_;
    Clock::time_point started_, next_check_{};
    std::string phase_ = "start";
    double shutdown_seconds_ = 0;
};

std::vector<Connection*> FuzzRun::connections() {
    std::vector<Connection*> all;
    for (auto* viewer : {witness_.get(), fast_witness_.get()})
        if (viewer) all.push_back(&viewer->connection());
    for (auto& probe : probes_) all.push_back(&probe->connection());
    if (warmup_) all.push_back(&warmup_->viewer().connection());
    for (auto& slot : slots_)
        if (slot.ws) all.push_back(slot.ws.get());
    for (auto& t : transients_) all.push_back(t.connection.get());
    if (admission_) all.push_back(admission_.get());
    return all;
}

void FuzzRun::pump_once(int timeout_ms) {
    pump(connections(), timeout_ms);
    auto now = Clock::now();
    for (auto* viewer : {witness_.get(), fast_witness_.get()})
        if (viewer) viewer->step(now);
    for (auto& probe : probes_) probe->step(now);
    for (auto& slot : slots_) handle_slot_messages(slot);
    for (auto& t : transients_) {
        t.connection->take_messages();
        if (t.hog && now >= t.next_ping) {  // a hog keeps its socket alive without ever saying hello
            t.connection->send_frame(9, "hog");
            t.next_ping = now + after(3);
        }
    }
    std::erase_if(transients_, [&](const Transient& t) {
        bool gone = t.connection->closed() || now >= t.until;
        if (gone && t.hog) --hogs_;
        return gone;
    });
    if (now >= next_check_) {
        next_check_ = now + after(0.2);
        check(now);
    }
}

void FuzzRun::wait_for(const std::function<bool()>& done, double timeout_seconds, const std::string& what) {
    auto deadline = Clock::now() + after(timeout_seconds);
    while (!done()) {
        if (Clock::now() > deadline) fail(what + ": not within " + std::to_string(int(timeout_seconds)) + " s");
        pump_once(5);
    }
}

// Any sanitizer report, uncaught exception or failed assertion in the server's log fails the run.
// at_exit: the process has ended, every report is whole.
void FuzzRun::check_reports(bool at_exit) {
    auto report = server_->first_report();
    if (!report) return;
    // A sanitizer's report is whole once its stack is written (an uncaught exception's or an
    // assertion's end the process and have none).
    bool sanitizer = report->find("Sanitizer") != std::string::npos || report->find("runtime error:") != std::string::npos;
    if (report->find("#0 ") == std::string::npos && sanitizer && !at_exit && server_->alive()) return;
    if (!at_exit) usleep(1000000);  // the rest of the report
    fail(std::string(at_exit ? "the server reported at exit" : "the server reported") + ":\n" + server_->first_report().value_or(*report));
}

void FuzzRun::check(Clock::time_point now) {
    check_reports(false);
    if (!server_->alive()) fail("the server ended (" + server_->how_it_ended() + ")");
    auto figures = server_->figures();
    peak_kib_ = std::max(peak_kib_, figures.resident_kib);
    for (auto* viewer : {witness_.get(), fast_witness_.get()}) {
        if (!viewer) continue;
        if (viewer->lost()) fail("a well-behaved witness lost its connection: " + viewer->describe());
        if (viewer->welcomed() && viewer->waiting_seconds(now) > options_.max_wait_seconds)
            fail("a well-behaved witness has waited " + std::to_string(int(viewer->waiting_seconds(now))) +
                 " s for a frame: " + viewer->describe());
    }
    // Issue 27 item 5: a socket that never joins, however busy, loses its slot.
    for (auto& t : transients_)
        if (t.hog && t.connection->phase() == Phase::Open &&
            seconds(now - t.connection->opened_at()) > kJoinDeadlineSeconds + kJoinDeadlineSlackSeconds)
            fail("a WebSocket that never said hello still holds its slot " + std::to_string(int(seconds(now - t.connection->opened_at()))) +
                 " s after it opened");
    if (baseline_.resident_kib > 0) {
        // What the views being served may rightly hold: 16 bytes per device pixel (the float
        // accumulation, the 8-bit image, the JPEG), each view clamped as the server does.
        long long view_kib = 0;
        for (auto& slot : slots_)
            if (slot.ws && !slot.ws->closed()) view_kib += slot.view_pixels * 16 / 1024;
        long budget_kib = options_.memory_budget_mib * 1024 + long(view_kib);
        if (figures.resident_kib - baseline_.resident_kib > budget_kib)
            fail("resident memory grew from " + std::to_string(baseline_.resident_kib / 1024) + " MiB to " +
                 std::to_string(figures.resident_kib / 1024) + " MiB, beyond the budget of " +
                 std::to_string(budget_kib / 1024) + " MiB");
        admission_probe(now);
    }
}

// Every few seconds a new viewer says hello; it must be welcomed unless the fuzzer itself holds
// the server's maximum of viewers (counting sockets without hello only while they are young).
void FuzzRun::admission_probe(Clock::time_point now) {
    if (admission_) {
        auto messages = admission_->take_messages();
        if (admission_->closed()) messages.push_back(Message{8, "closed, upgrade status " + std::to_string(admission_->upgrade_status())});
        for (auto& message : messages) {
            json parsed = json::parse(message.data, nullptr, false);
            std::string type = parsed.is_object() ? parsed.value("type", "") : "";
            if (type == "welcome") {
                admission_.reset();
                ++admissions_;
                return;
            }
            if (type == "error" || message.opcode == 8) {
                int held = 2;  // the witnesses
                for (auto& slot : slots_) held += slot.ws && !slot.ws->closed();
                for (auto& t : transients_)
                    if (t.connection->phase() == Phase::Open &&
                        seconds(now - t.connection->opened_at()) < kJoinDeadlineSeconds + kJoinDeadlineSlackSeconds)
                        ++held;
                if (held < kMaxViewers)
                    fail("a new viewer was turned away (" + message.data + ") while the fuzzer held only " +
                         std::to_string(held) + " connections that were greeted or younger than the join deadline");
                admission_.reset();
                return;
            }
        }
        if (admission_ && seconds(now - admission_sent_) > 10) fail("a new viewer got no welcome within 10 s");
        return;
    }
    if (now < next_admission_) return;
    next_admission_ = now + after(5);
    admission_ = std::make_unique<Connection>(server_->port(), "127.0.4." + std::to_string(1 + admissions_ % 250));
    admission_->request_upgrade("/ws");
    admission_->send_text(hello_message().dump());
    admission_sent_ = now;
}

// ---- phases ----
void FuzzRun::start_witnesses() {
    witness_ = std::make_unique<WellBehavedViewer>(server_->port(), ViewerSpec{"127.0.0.2", kWitnessRoom, 320, 240, 20, ""});
    wait_for([&] { return witness_->frames() > 0 && !witness_->catalog().empty(); }, 60, "the witness's first frame");
    catalog_ = witness_->catalog();
    if (enabled("fast_witness")) {
        // Issue 27 item 2: a small view comes at a high rate, and acking each frame as asked, with
        // input at 60 Hz, must not get the viewer's acks rate-limited away.
        fast_witness_ = std::make_unique<WellBehavedViewer>(server_->port(), ViewerSpec{"127.0.0.3", "witness-fast", 160, 120, 60, ""});
        wait_for([&] { return fast_witness_->frames() > 0; }, 60, "the fast witness's first frame");
    }
}

// Issue 27 item 4: select a scene not yet loaded, then one that is: the room must end on the
// second, whichever load finishes first. A second room asking for the slow scene shares its load,
// so its switch says when the first room's superseded load has landed.
void FuzzRun::race_probe(const std::string& slow, const std::string& fast) {
    phase_ = "select race probe (" + slow + ", then " + fast + ")";
    auto& racing = *probes_.emplace_back(
        std::make_unique<WellBehavedViewer>(server_->port(), ViewerSpec{"127.0.0.4", "race-probe", 64, 48, 5, ""}));
    wait_for([&] { return racing.room_messages() > 0; }, 60, "the probe's room");
    racing.select_scene(slow);
    racing.select_scene(fast);
    auto& landing = *probes_.emplace_back(
        std::make_unique<WellBehavedViewer>(server_->port(), ViewerSpec{"127.0.0.5", "race-probe-landing", 64, 48, 5, slow}));
    wait_for([&] { return landing.scene() == slow; }, kSlowLoadSeconds, "scene " + slow + " loading for a second room");
    // Room news go out at most ten times a second.
    auto until = Clock::now() + after(0.5);
    while (Clock::now() < until) pump_once(5);
    if (racing.scene() != fast)
        fail("select_scene " + slow + " then " + fast + ": the room ended on '" + racing.scene() + "', not the last choice");
    for (auto& probe : probes_) probe->leave();
    probes_.clear();
}

// Loads every scene (scene_warmup.h), so that resident memory measured after this is the
// server's working set.
void FuzzRun::preload_scenes() {
    warmup_ = std::make_unique<SceneWarmup>(server_->port(), "127.0.0.4", catalog_);
    while (!warmup_->step(Clock::now())) {
        phase_ = "loading every scene (now " + warmup_->loading() + ", in room warm-up)";
        if (warmup_->loading_seconds(Clock::now()) > 180) fail("scene " + warmup_->loading() + " did not load within 180 s");
        pump_once(5);
    }
    warmup_->viewer().leave();
    warmup_.reset();
}

void FuzzRun::fuzz() {
    phase_ = "fuzzing";
    for (int i = 0; i < options_.slots; ++i) {
        Slot slot;
        slot.index = i;
        slot.source = "127.0.1." + std::to_string(i + 1);
        slot.context.scenes = catalog_;
        slot.context.rooms = kRooms;
        slot.context.rooms.push_back("own-" + std::to_string(i));
        slots_.push_back(std::move(slot));
    }
    std::vector<const Kind*> drawn;
    int total_weight = 0;
    for (const auto& kind : kKinds)
        if (enabled(kind.name)) {
            drawn.push_back(&kind);
            total_weight += kind.weight;
        }
    if (drawn.empty()) fail("no action kind is enabled (--only / --skip)");
    Rng rng(options_.seed);
    auto start = Clock::now(), end = start + after(options_.seconds);
    auto step_interval = after(1 / options_.actions_per_second);
    auto next_step = start;
    while (Clock::now() < end) {
        pump_once(1);
        for (int burst = 0; burst < 8 && Clock::now() >= next_step; ++burst) {
            next_step += step_interval;
            // Three draws a step whatever happens, so that what one action does to the state of
            // a slot never shifts the sequence of the others.
            Slot& slot = slots_[rng.next() % slots_.size()];
            long long ticket = (long long)(rng.next() % std::uint64_t(total_weight));
            std::uint64_t parameter = rng.next();
            const Kind* kind = drawn.back();
            for (const Kind* k : drawn) {
                if (ticket < k->weight) {
                    kind = k;
                    break;
                }
                ticket -= k->weight;
            }
            act(std::uint64_t(steps_), slot, *kind, parameter);
            ++steps_;
        }
        if (Clock::now() > next_step + after(1)) next_step = Clock::now();  // fell behind: drop, do not race
    }
}

// All fuzz clients go; the server must let go of every one of them.
void FuzzRun::wind_down() {
    phase_ = "winding down";
    for (auto& slot : slots_) slot.ws.reset();
    transients_.clear();
    admission_.reset();
    auto viewers = [&]() -> int {
        json health = json::parse([&] {
            std::string response = http_get(server_->port(), "/healthz");
            auto body = response.find("\r\n\r\n");
            return body == std::string::npos ? std::string() : response.substr(body + 4);
        }(), nullptr, false);
        return health.is_object() ? health.value("viewers", -1) : -1;
    };
    int witnesses = 1 + (fast_witness_ != nullptr);
    wait_for([&] { return viewers() == witnesses; }, 30, "the server dropping every fuzz client's session (/healthz viewers)");
    // Sockets in the kernel's hands and threads of loads still running take a moment to go.
    auto settled = [&] {
        auto now = server_->figures();
        return now.open_fds <= baseline_.open_fds && now.threads <= baseline_.threads;
    };
    auto until = Clock::now() + after(15);
    while (!settled() && Clock::now() < until) pump_once(20);
    auto now = server_->figures();
    if (!settled())
        fail("after every fuzz client left the server holds " + std::to_string(now.open_fds) + " file descriptors and " +
             std::to_string(now.threads) + " threads, " + std::to_string(baseline_.open_fds) + " and " +
             std::to_string(baseline_.threads) + " before the fuzzing");
    for (auto* viewer : {witness_.get(), fast_witness_.get()})
        if (viewer) viewer->leave();
    pump_once(50);
    phase_ = "stopping the server";
    shutdown_seconds_ = server_->stop(20);
    check_reports(true);
    if (server_->how_it_ended() != "exit 0") fail("the server ended with " + server_->how_it_ended() + " on SIGTERM");
    if (shutdown_seconds_ > 10) fail("the server took " + std::to_string(int(shutdown_seconds_)) + " s to stop on SIGTERM");
}

// ---- actions ----
Transient& FuzzRun::transient(double hold_seconds, const std::string& source) {
    static int next_address = 0;
    std::string from = source.empty() ? "127.0.2." + std::to_string(1 + (next_address++ % 250)) : source;
    transients_.push_back(Transient{std::make_unique<Connection>(server_->port(), from), Clock::now() + after(hold_seconds)});
    ++connections_opened_;
    return transients_.back();
}

std::string FuzzRun::open_ws(Slot& slot, Rng& rng, bool preamble) {
    slot.ws = std::make_unique<Connection>(server_->port(), slot.source, rng.chance(0.2) ? 4096 : 0);
    ++connections_opened_;
    slot.joined.clear();
    slot.view_pixels = 0;
    slot.context.next_seq = 1;
    slot.context.last_frame = 0;
    slot.acks = rng.chance(0.85);
    slot.gentle = rng.chance(0.6);
    slot.url_room = rng.chance(0.5) ? rng.pick(slot.context.rooms) : "";
    std::string headers;
    if (rng.chance(0.1))
        headers = rng.chance(0.5) ? "Origin: http://127.0.0.1\r\n" : "Origin: http://evil.example\r\n";
    slot.ws->request_upgrade(slot.url_room.empty() ? "/ws" : "/ws?room=" + slot.url_room, headers);
    std::string what = "connect" + (slot.url_room.empty() ? "" : " ?room=" + slot.url_room);
    if (preamble) {
        slot.ws->send_text(hello_message().dump());
        std::string room = pick_room(slot, rng, false);
        if (!room.empty()) {
            send(slot, join_message(rng, room, slot.context));
            what += ", hello, join " + room;
        }
        json view = view_message(rng, false);
        slot.view_pixels = view["width"].get<long long>() * view["height"].get<long long>();
        send(slot, view);
        what += ", view";
    }
    return what;
}

Connection& FuzzRun::ws_of(Slot& slot, Rng& rng) {
    if (!slot.ws || slot.ws->closed() || slot.ws->phase() == Phase::Http) {
        std::string what = open_ws(slot, rng, rng.chance(0.8));
        if (trace_) trace_ << "                                    (re)" << what << "\n";
    }
    return *slot.ws;
}

// A room to join: one of the shared rooms, the slot's own, the one its URL names, or now and
// then a fresh name (rooms come and go, up to the server's maximum). Without rejoins (item 1 of
// issue 27) never one this connection joined before.
std::string FuzzRun::pick_room(Slot& slot, Rng& rng, bool rejoin) {
    if (rejoin) {
        if (slot.joined.empty()) return "";
        std::vector<std::string> joined(slot.joined.begin(), slot.joined.end());
        return rng.pick(joined);
    }
    std::string room = !slot.url_room.empty() && rng.chance(0.8) ? slot.url_room
                       : rng.chance(0.1)                          ? "r" + std::to_string(rng.between(0, 199))
                                                                  : rng.pick(slot.context.rooms);
    if (!enabled("rejoin") && slot.joined.count(room)) return "";
    // A join the server turns away (another room than the URL's) joins nothing.
    if (slot.url_room.empty() || slot.url_room == room) slot.joined.insert(room);
    return room;
}

void FuzzRun::handle_slot_messages(Slot& slot) {
    if (!slot.ws) return;
    auto now = Clock::now();
    if (!slot.ws->reading() && now >= slot.stalled_until) slot.ws->set_reading(true);
    for (auto& message : slot.ws->take_messages()) {
        if (message.opcode == 2) {
            auto header = protocol::decode_frame_header(message.data);
            if (header) {
                ++frames_to_fuzz_;
                slot.context.last_frame = header->frame_id;
                if (slot.acks) slot.ws->send_text(ack_message(header->frame_id).dump());
            }
        } else if (message.opcode == 1) {
            json parsed = json::parse(message.data, nullptr, false);
            if (parsed.is_object() && parsed.value("type", "") == "error") ++error_counts_[parsed.value("code", "?")];
        } else if (message.opcode == 8) {
            ++close_counts_[message.close_code() ? std::to_string(message.close_code()) : "empty"];
        }
    }
}

void FuzzRun::act(std::uint64_t step, Slot& slot, const Kind& kind, std::uint64_t parameter) {
    Rng rng(parameter);
    std::string name = kind.name;
    if (slot.gentle && slot.ws && !slot.ws->closed() && kHostileKinds.count(name) && rng.chance(0.9)) name = rng.pick(kGentleKinds);
    std::string what = action(slot, name, rng);
    ++kind_counts_[name];
    char line[96];
    std::snprintf(line, sizeof line, "%8.3f s  step %7llu  slot %2d%s %-18s ", seconds(Clock::now() - started_),
                  (unsigned long long)step, slot.index, slot.gentle ? "g" : " ", name.c_str());
    std::string entry = line + what;
    if (trace_) trace_ << entry << "\n";
    recent_.push_back(std::move(entry));
    if (recent_.size() > 40) recent_.pop_front();
}

// Performs one action of the given kind for the slot; says what it did.
std::string FuzzRun::action(Slot& slot, const std::string& kind, Rng& rng) {
    auto text = [&](const std::string& t) { ws_of(slot, rng).send_text(t); };
    if (kind == "connect") {
        if (slot.ws) slot.ws->close(rng.chance(0.5));
        return open_ws(slot, rng, rng.chance(0.75));
    }
    if (kind == "hello") {
        text(hello_message().dump());
        return "hello";
    }
    if (kind == "hello_bad_version") {
        json hello = {{"type", "hello"}, {"protocol", rng.pick(std::vector<long long>{0, 2, -1, 2147483647, 4294967297LL})}};
        text(hello.dump());
        return hello.dump();
    }
    if (kind == "join" || kind == "rejoin") {
        ws_of(slot, rng);
        std::string room = pick_room(slot, rng, kind == "rejoin");
        if (room.empty()) return "(no room left to join)";
        json join = join_message(rng, room, slot.context);
        text(join.dump());
        return join.dump();
    }
    if (kind == "view" || kind == "large_view") {
        json view = view_message(rng, kind == "large_view");
        double w = view["width"].get<double>() * view.value("dpr", 1.0), h = view["height"].get<double>() * view.value("dpr", 1.0);
        double shrink = std::min({1.0, 1920 / w, 1080 / h});  // as the server clamps (ServerConfig's limits)
        ws_of(slot, rng);
        slot.view_pixels = (long long)(std::max(16.0, w * shrink) * std::max(16.0, h * shrink));
        text(view.dump());
        return view.dump();
    }
    if (kind == "input") {
        ws_of(slot, rng);
        text(input_message(rng, slot.context.next_seq++).dump());
        return "seq " + std::to_string(slot.context.next_seq - 1);
    }
    if (kind == "input_out_of_order") {
        ws_of(slot, rng);
        std::uint32_t seq = rng.chance(0.5) ? std::uint32_t(rng.between(0, slot.context.next_seq)) : 4294967295u;
        text(input_message(rng, seq).dump());
        return "seq " + std::to_string(seq) + " after " + std::to_string(slot.context.next_seq - 1);
    }
    if (kind == "shading") {
        json shading = shading_message(rng);
        text(shading.dump());
        return shading.dump();
    }
    if (kind == "reset") {
        text(reset_message().dump());
        return "reset";
    }
    if (kind == "select_scene") {
        json select = select_message(rng, slot.context);
        text(select.dump());
        return select.dump();
    }
    if (kind == "select_burst") {
        json select = select_message(rng, slot.context);
        long long n = rng.between(5, 40);
        for (long long i = 0; i < n; ++i) text(select.dump());
        return std::to_string(n) + " x " + select.dump();
    }
    if (kind == "ack") {
        ws_of(slot, rng);
        text(ack_message(slot.context.last_frame).dump());
        return "frame " + std::to_string(slot.context.last_frame);
    }
    if (kind == "ack_bogus") {
        ws_of(slot, rng);
        long long frame = rng.pick(std::vector<long long>{0, 1, (long long)slot.context.last_frame + 1,
                                                          (long long)slot.context.last_frame + 1000, 4294967295LL});
        text(ack_message(std::uint32_t(frame)).dump());
        return "frame " + std::to_string(frame);
    }
    if (kind == "mutated") {
        ws_of(slot, rng);
        json base = !vector_valid_.empty() && rng.chance(0.3) ? rng.pick(vector_valid_) : any_valid_message(rng, slot.context);
        std::string mutated = mutate(rng, base);
        text(mutated);
        return mutated.substr(0, 120);
    }
    if (kind == "vector_invalid") {
        if (vector_invalid_.empty()) return "(no vectors)";
        const std::string& invalid = rng.pick(vector_invalid_);
        text(invalid);
        return invalid.substr(0, 120);
    }
    if (kind == "text_junk") {
        std::string junk = junk_text(rng);
        text(junk);
        return std::to_string(junk.size()) + " bytes";
    }
    if (kind == "deep_nesting") {
        std::string nested = deep_nesting(rng);
        text(nested);
        return std::to_string(nested.size()) + " bytes, " + nested.substr(0, 12) + "...";
    }
    if (kind == "binary_junk") {
        std::string junk = rng.chance(0.3) ? hello_message().dump() : rng.bytes(std::size_t(rng.between(0, 5000)));
        ws_of(slot, rng).send_frame(2, junk);
        return std::to_string(junk.size()) + " bytes";
    }
    if (kind == "oversize" || kind == "huge") {
        // Past the protocol's 64 KiB (an error, then close 1009), or past the WebSocket layer's
        // 1 MiB (dropped without a close frame).
        std::size_t size = kind == "oversize" ? std::size_t(rng.between(protocol::kMaxMessageBytes + 1, 1000000))
                                              : std::size_t(rng.between(1 << 20, 3 << 20));
        std::string big = R"({"type": "hello", "protocol": 1, "client": ")" + std::string(size, 'x') + "\"}";
        text(big);
        return std::to_string(big.size()) + " bytes";
    }
    if (kind == "fragmented") {
        Connection& ws = ws_of(slot, rng);
        std::string message = any_valid_message(rng, slot.context).dump();
        int variant = int(rng.between(0, 3));
        std::size_t pieces = std::size_t(rng.between(2, 6)), at = 0;
        for (std::size_t i = 0; i < pieces; ++i) {
            std::size_t end = i + 1 == pieces ? message.size() : std::min(message.size(), at + message.size() / pieces);
            FrameOptions piece;
            piece.fin = i + 1 == pieces && variant != 3;  // 3: never finished
            int opcode = i == 0 && variant != 1 ? 1 : 0;   // 1: starts with a continuation
            if (variant == 2 && i == 1) opcode = 1;         // 2: a new message in the middle of one
            ws.send_frame(opcode, std::string_view(message).substr(at, end - at), piece);
            if (rng.chance(0.3)) ws.send_frame(9, "mid");  // control frames may come between pieces
            at = end;
        }
        return "variant " + std::to_string(variant) + ", " + std::to_string(pieces) + " pieces of " + message.substr(0, 60);
    }
    if (kind == "bad_framing") {
        Connection& ws = ws_of(slot, rng);
        std::string payload = any_valid_message(rng, slot.context).dump();
        switch (rng.between(0, 6)) {
            case 0: ws.send_frame(1, payload, FrameOptions{.masked = false}); return "unmasked";
            case 1: ws.send_frame(1, payload, FrameOptions{.rsv = int(rng.between(1, 7))}); return "reserved bits";
            case 2: {
                int opcode = rng.pick(std::vector<int>{3, 4, 5, 6, 7, 11, 12, 13, 14, 15});
                ws.send_frame(opcode, payload);
                return "opcode " + std::to_string(opcode);
            }
            case 3: ws.send_frame(9, std::string(std::size_t(rng.between(126, 2000)), 'p')); return "control frame over 125 bytes";
            case 4: ws.send_frame(9, "x", FrameOptions{.fin = false}); return "fragmented ping";
            case 5: {
                FrameOptions cut;
                cut.truncate_to = std::size_t(rng.between(1, 8));
                ws.send_frame(1, payload, cut);
                ws.send_frame(1, payload);
                return "a frame cut short, then another";
            }
            default: {
                std::string header("\x81\xff", 2);  // text, masked, 64-bit length
                header += rng.bytes(12);
                ws.send_raw(header);
                return "a 64-bit length with random bytes";
            }
        }
    }
    if (kind == "ping") {
        ws_of(slot, rng).send_frame(9, rng.bytes(std::size_t(rng.between(0, 125))));
        return "ping";
    }
    if (kind == "ping_flood") {
        // Pings from a socket that stops reading: the pongs must not pile up in the server.
        Connection& ws = ws_of(slot, rng);
        long long n = rng.between(20000, 200000);
        for (long long i = 0; i < n; ++i) ws.send_frame(9, "flood");
        ws.set_reading(false);
        slot.stalled_until = Clock::now() + after(rng.uniform(5, 30));
        return std::to_string(n) + " pings, not reading";
    }
    if (kind == "pong") {
        ws_of(slot, rng).send_frame(10, rng.bytes(std::size_t(rng.between(0, 125))));
        return "unasked pong";
    }
    if (kind == "flood") {
        Connection& ws = ws_of(slot, rng);
        long long n = rng.between(300, 1500);
        for (long long i = 0; i < n; ++i) ws.send_text(input_message(rng, slot.context.next_seq++).dump());
        return std::to_string(n) + " inputs at once";
    }
    if (kind == "close_clean" || kind == "close_bad_code") {
        Connection& ws = ws_of(slot, rng);
        int code = kind == "close_clean" ? int(rng.pick(std::vector<long long>{1000, 1001, 4000, 4999}))
                                         : int(rng.pick(std::vector<long long>{0, 1, 999, 1004, 1005, 1006, 1015, 1016, 2999, 5000, 65535}));
        std::string payload{char(code >> 8), char(code & 0xff)};
        if (rng.chance(0.3)) payload += rng.chance(0.5) ? std::string("bye") : std::string("\xff\xfe", 2);
        if (kind == "close_bad_code" && rng.chance(0.2)) payload = "x";  // a one-byte close payload
        ws.send_frame(8, payload);
        if (rng.chance(0.3)) ws.send_text(hello_message().dump());  // after the close: must be ignored
        return "code " + std::to_string(code);
    }
    if (kind == "close_abrupt") {
        if (!slot.ws) return "(nothing open)";
        bool reset = rng.chance(0.5);
        slot.ws->close(reset);
        return reset ? "RST" : "FIN";
    }
    if (kind == "half_close") {
        ws_of(slot, rng).shutdown_write();
        return "FIN, still reading";
    }
    if (kind == "stall_read") {
        Connection& ws = ws_of(slot, rng);
        double hold = rng.uniform(1, 20);
        ws.set_reading(false);
        slot.stalled_until = Clock::now() + after(hold);
        return "not reading for " + std::to_string(int(hold)) + " s";
    }
    if (kind == "http_get") {
        std::string path = rng.pick(std::vector<std::string>{
            "/", "/index.html", "/healthz", "/favicon.ico", "/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
            "/assets/../../server/net/server.cpp", "/ws", "/?" + std::string(4000, 'q'), "/" + std::string(9000, 'a'),
            script_paths_.empty() ? "/" : rng.pick(script_paths_), "//etc/passwd", "/assets/%00"});
        std::string method = rng.pick(std::vector<std::string>{"GET", "GET", "HEAD", "POST", "OPTIONS"});
        std::string version = rng.chance(0.85) ? "HTTP/1.1" : "HTTP/1.0";
        transient(5).connection->send_raw(method + " " + path + " " + version + "\r\nHost: 127.0.0.1\r\n" +
                                          (rng.chance(0.5) ? "Connection: close\r\n" : "") + "\r\n");
        return method + " " + path.substr(0, 60) + " " + version;
    }
    if (kind == "http_junk") {
        std::string request = rng.pick(std::vector<std::string>{
            "\r\n\r\n", "GET\r\n\r\n", "GET / HTTP/9.9\r\n\r\n", "GET / HTTP/1.1\r\nHost: x\r\n" + std::string(100000, 'h') + "\r\n\r\n",
            "GET / HTTP/1.1\r\nContent-Length: 10\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
            "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999\r\n\r\nabc",
            "GET / HTTP/1.1\r\nHost: x\r\nX: \x01\x02\x7f\r\n\r\n", "GET / HTTP/1.1\nHost: x\n\n"});
        if (rng.chance(0.3)) request = rng.bytes(std::size_t(rng.between(1, 3000)));
        transient(5).connection->send_raw(request);
        return std::to_string(request.size()) + " bytes";
    }
    if (kind == "http_pipeline") {
        // Issue 27 item 3: pipelined GETs of the client's script on a socket never read.
        std::string path = script_paths_.empty() ? "/index.html" : rng.pick(script_paths_);
        long long n = rng.between(500, 3000);
        std::string requests;
        for (long long i = 0; i < n; ++i) requests += "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
        Transient& t = transient(rng.uniform(10, 30));
        t.connection->set_reading(false);
        t.connection->send_raw(requests);
        return std::to_string(n) + " x GET " + path + ", never read";
    }
    if (kind == "half_open_http") {
        Transient& t = transient(rng.uniform(5, 40));
        switch (rng.between(0, 3)) {
            case 0: return "connected, silent";
            case 1: t.connection->send_raw("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n"); return "request without its blank line";
            case 2: t.connection->send_raw("GET /ws HTTP/1.1\r\nUpgrade: websocket\r\nConnection: Upg"); return "upgrade cut short";
            default:
                t.connection->request_upgrade("/ws");
                t.connection->send_frame(1, hello_message().dump(), FrameOptions{.truncate_to = 5});
                return "a frame cut short, then silence";
        }
    }
    if (kind == "bad_upgrade") {
        Transient& t = transient(5);
        std::string request;
        switch (rng.between(0, 5)) {
            case 0: t.connection->request_upgrade("/ws?room=../../etc"); request = "bad room"; break;
            case 1: t.connection->request_upgrade("/ws?room=" + std::string(300, 'r')); request = "long room"; break;
            case 2: t.connection->request_upgrade("/ws", "Origin: http://evil.example\r\n"); request = "foreign origin"; break;
            case 3:
                t.connection->send_raw("GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 8\r\n\r\n");
                request = "version 8, no key";
                break;
            case 4: t.connection->request_upgrade("/ws?room=a&room=b&x=%00"); request = "odd query"; break;
            default:
                t.connection->request_upgrade("/ws");
                request = "frames before the answer";
                break;
        }
        // Frames right after the request, not waiting for the answer (a refused upgrade must not
        // read them as a WebSocket).
        t.connection->send_frame(1, hello_message().dump(), {}, true);
        t.connection->send_frame(1, join_message(rng, "a", slot.context).dump(), {}, true);
        return request;
    }
    if (kind == "slot_hog") {
        // Issue 27 item 5: sockets that never say hello but answer pings and ping themselves.
        if (hogs_ >= kMaxHogs) return "(enough hogs)";
        int opened = 0;
        for (; opened < 8 && hogs_ < kMaxHogs; ++opened, ++hogs_, ++hogs_opened_) {
            // Eight an address, the most the server lets one address hold.
            Transient& t = transient(kJoinDeadlineSeconds * 6, "127.0.3." + std::to_string(1 + (hogs_opened_ / 8) % 250));
            t.hog = true;
            t.next_ping = Clock::now() + after(3);
            t.connection->request_upgrade("/ws");
        }
        return std::to_string(opened) + " sockets without hello (" + std::to_string(hogs_) + " open)";
    }
    if (kind == "select_race") {
        // Two selects at once, the first of a scene chosen at random: with every scene loaded by
        // now the loads race only for time, and the room must still end on the second.
        json first = select_message(rng, slot.context), second = select_message(rng, slot.context);
        text(first.dump());
        text(second.dump());
        return first.dump() + " then " + second.dump();
    }
    return "(unknown kind)";
}

// ---- reports ----
std::string FuzzRun::replay_command() const {
    std::string command;
    for (std::size_t i = 0; i < argv_.size(); ++i) {
        if (argv_[i] == "--seed") {
            ++i;
            continue;
        }
        command += (i ? " " : "") + argv_[i];
    }
    return command + " --seed " + std::to_string(options_.seed);
}

void FuzzRun::print_summary(const std::string& verdict) {
    auto figures = server_ && server_->alive() ? server_->figures() : ProcessFigures{};
    std::printf("\nlive fuzz: %s\n", verdict.c_str());
    std::printf("  seed %llu, %.0f s of fuzzing, %ld actions, %ld connections opened, %ld frames to fuzz clients\n",
                (unsigned long long)options_.seed, options_.seconds, steps_, connections_opened_, frames_to_fuzz_);
    for (auto* viewer : {witness_.get(), fast_witness_.get()})
        if (viewer) std::printf("  witness: %s\n", viewer->describe().c_str());
    std::printf("  server resident memory: %ld MiB after warm-up, peak %ld MiB (budget +%ld MiB and the views' pixels)\n",
                baseline_.resident_kib / 1024, peak_kib_ / 1024, options_.memory_budget_mib);
    if (baseline_.open_fds >= 0)
        std::printf("  file descriptors %d, threads %d after warm-up%s\n", baseline_.open_fds, baseline_.threads,
                    figures.open_fds >= 0 ? (", " + std::to_string(figures.open_fds) + " and " + std::to_string(figures.threads) + " now").c_str() : "");
    if (shutdown_seconds_ > 0) std::printf("  stopped on SIGTERM in %.1f s\n", shutdown_seconds_);
    auto list = [](const char* title, const std::map<std::string, long>& counts) {
        std::string line;
        for (auto& [name, count] : counts) line += " " + name + " " + std::to_string(count);
        std::printf("  %s:%s\n", title, line.empty() ? " none" : line.c_str());
    };
    list("actions", kind_counts_);
    list("errors the server sent", error_counts_);
    list("close codes the server sent", close_counts_);
}

int FuzzRun::run() {
    started_ = Clock::now();
    std::printf("live fuzz: seed %llu (replay: %s)\n", (unsigned long long)options_.seed, replay_command().c_str());
    std::fflush(stdout);
    if (!options_.trace.empty()) trace_.open(options_.trace);
    // The protocol's own test vectors seed the mutations.
    if (std::ifstream in(options_.vectors); in) {
        json vectors = json::parse(in, nullptr, false);
        if (vectors.is_object()) {
            for (auto& v : vectors.value("valid", json::array())) vector_valid_.push_back(v["message"]);
            for (auto& v : vectors.value("invalid", json::array())) vector_invalid_.push_back(v.value("text", ""));
        }
    }
    if (vector_valid_.empty()) {
        std::fprintf(stderr, "live fuzz: no test vectors in %s\n", options_.vectors.c_str());
        return 2;
    }
    if (fs::is_directory(fs::path(options_.web) / "assets"))
        for (auto& file : fs::directory_iterator(fs::path(options_.web) / "assets"))
            script_paths_.push_back("/assets/" + file.path().filename().string());
    std::string log = options_.server_log.empty() ? "/tmp/bolyai-live-fuzz-" + std::to_string(getpid()) + ".log" : options_.server_log;
    server_ = std::make_unique<ServerUnderTest>(options_.server,
                                                std::vector<std::string>{"--scenes", options_.scenes, "--web", options_.web}, log);
    if (!server_->ready()) {
        std::fprintf(stderr, "live fuzz: the server did not come up (%s); its log:\n%s", server_->how_it_ended().c_str(),
                     server_->log_tail(40).c_str());
        return 2;
    }
    std::printf("live fuzz: %s serving on port %d (pid %d, log %s)\n", options_.server.c_str(), server_->port(),
                int(server_->pid()), log.c_str());
    std::fflush(stdout);
    try {
        phase_ = "witnesses joining";
        start_witnesses();
        if (enabled("select_race")) {
            // The heaviest scene not loaded yet (the default scene is), then the default scene.
            std::string slow;
            for (auto& id : catalog_)
                if (id != witness_->scene() && (slow.empty() || id.find("bigger") != std::string::npos)) slow = id;
            if (!slow.empty()) race_probe(slow, witness_->scene());
        }
        preload_scenes();
        auto settle_until = Clock::now() + after(3);
        while (Clock::now() < settle_until) pump_once(5);
        baseline_ = server_->figures();
        peak_kib_ = baseline_.resident_kib;
        std::printf("live fuzz: warm-up done in %.0f s (%zu scenes loaded, %ld MiB resident); fuzzing for %.0f s\n",
                    seconds(Clock::now() - started_), catalog_.size(), baseline_.resident_kib / 1024, options_.seconds);
        std::fflush(stdout);
        fuzz();
        wind_down();
    } catch (const Failure& failure) {
        std::printf("\nlive fuzz: FAILED while %s, %.1f s after the start, at step %ld:\n%s\n", phase_.c_str(),
                    seconds(Clock::now() - started_), steps_, failure.what.c_str());
        std::printf("\nthe last actions before it:\n");
        for (auto& entry : recent_) std::printf("  %s\n", entry.c_str());
        if (server_->alive()) server_->stop(5);
        if (failure.what.find("reported") == std::string::npos)
            std::printf("\nthe server's log ends:\n%s", server_->log_tail(15).c_str());
        print_summary("FAILED");
        std::printf("\nreplay: %s\n", replay_command().c_str());
        return 1;
    }
    print_summary("passed");
    return 0;
}

}  // namespace
}  // namespace bolyai::live

int main(int argc, char** argv) {
    bolyai::live::Options options;
    CLI::App app{"The live fuzzer: many hostile and odd clients against a running bolyai serve (tests/fuzz/README.md)"};
    app.add_option("--server", options.server, "The bolyai binary to serve (built with sanitizers)")->required();
    app.add_option("--scenes", options.scenes, "Scene folder for the server")->capture_default_str();
    app.add_option("--web", options.web, "The built client for the server")->capture_default_str();
    app.add_option("--vectors", options.vectors, "The protocol's client message vectors")->capture_default_str();
    auto* seed = app.add_option("--seed", options.seed, "Seed of the action sequence (default: from the clock)");
    app.add_option("--seconds", options.seconds, "How long to fuzz, after the warm-up")->capture_default_str();
    app.add_option("--clients", options.slots, "Fuzz clients at once")->check(CLI::Range(1, 200))->capture_default_str();
    app.add_option("--rate", options.actions_per_second, "Actions per second, all clients together")->capture_default_str();
    app.add_option("--skip", options.skip, "Leave out these action kinds");
    app.add_option("--only", options.only, "Only these action kinds (for narrowing a failure down)");
    app.add_option("--max-wait", options.max_wait_seconds, "Longest a witness may wait for a frame (s)")->capture_default_str();
    app.add_option("--memory-budget", options.memory_budget_mib,
                   "Growth of resident memory over the warm-up's allowed beyond what the views' pixels need (MiB)")
        ->capture_default_str();
    app.add_option("--trace", options.trace, "Write every action to this file");
    app.add_option("--server-log", options.server_log, "The server's output (default: /tmp/bolyai-live-fuzz-PID.log)");
    CLI11_PARSE(app, argc, argv);
    if (!*seed) options.seed = std::uint64_t(std::chrono::system_clock::now().time_since_epoch().count()) % 1000000000ull;
    std::vector<std::string> args(argv, argv + argc);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    return bolyai::live::FuzzRun(options, args).run();
}
