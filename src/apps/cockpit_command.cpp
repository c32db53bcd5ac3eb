#include "cockpit_command.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>
#include <sys/socket.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "udp_link.hpp"
#include "mavoid/ground/cockpit.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/io/tlog.hpp"
#include "mavoid/io/output_folder.hpp"
#include "mavoid/io/world_json.hpp"

namespace mavoid::apps {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::atomic<bool> g_stop{false};

// Connections waiting to be accepted: more than the pages a test or a class opens at once.
constexpr int kHttpBacklog = 128;

// Events for the pages: a ring of the latest, each numbered; every page's stream keeps its own
// place in it. A page that falls more than the ring behind is told to start again from the
// history (it missed events), so no page can make the cockpit hold more.
class EventHub {
 public:
  explicit EventHub(std::size_t capacity) : capacity_(capacity) {}
  void publish(std::string event) {
    {
      std::lock_guard<std::mutex> lock(m_);
      ring_.push_back({next_++, std::move(event)});
      if (ring_.size() > capacity_) ring_.pop_front();
    }
    cv_.notify_all();
  }
  // The events after `cursor`, waiting up to `wait` for one; the cursor moves past them.
  // `behind` when the page missed some (they left the ring).
  std::vector<std::string> after(std::uint64_t& cursor, std::chrono::milliseconds wait, bool& behind) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, wait, [&] { return closed_ || next_ > cursor + 1; });
    std::vector<std::string> out;
    behind = !ring_.empty() && ring_.front().first > cursor + 1;
    for (const auto& [seq, e] : ring_)
      if (seq > cursor) out.push_back(e);
    if (!ring_.empty()) cursor = std::max(cursor, ring_.back().first);
    return out;
  }
  [[nodiscard]] std::uint64_t last() {
    std::lock_guard<std::mutex> lock(m_);
    return next_ - 1;
  }
  void close() {
    {
      std::lock_guard<std::mutex> lock(m_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  [[nodiscard]] bool closed() {
    std::lock_guard<std::mutex> lock(m_);
    return closed_;
  }

 private:
  std::size_t capacity_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::pair<std::uint64_t, std::string>> ring_;
  std::uint64_t next_ = 1;
  bool closed_ = false;
};

std::string sse(const std::string& type, const std::string& data) { return "event: " + type + "\ndata: " + data + "\n\n"; }

struct HostPort {
  std::string host;
  int port = 0;
};

HostPort parse_http(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw BadInput{fmt::format("--http '{}' is not HOST:PORT (such as 127.0.0.1:8080)", text)};
  HostPort hp{text.substr(0, colon), 0};
  in_addr addr{};
  if (::inet_pton(AF_INET, hp.host.c_str(), &addr) != 1)
    throw BadInput{fmt::format("--http '{}': '{}' is not an IPv4 address", text, hp.host)};
  const std::string port = text.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 1 || p > 65535) throw BadInput{fmt::format("--http '{}': port must be in [1, 65535]", text)};
  hp.port = static_cast<int>(p);
  return hp;
}

// The page's files, read once at start: only these are served, by exact name.
std::map<std::string, std::pair<std::string, std::string>> load_assets(const fs::path& dir) {
  static const std::map<std::string, std::string> kTypes{{".html", "text/html; charset=utf-8"},
                                                         {".js", "text/javascript; charset=utf-8"},
                                                         {".css", "text/css; charset=utf-8"},
                                                         {".png", "image/png"}};
  std::map<std::string, std::pair<std::string, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw BadInput{fmt::format("--assets {}: not a folder with the cockpit's page", dir.string())};
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const auto type = kTypes.find(entry.path().extension().string());
    if (type == kTypes.end() || entry.file_size() > (16u << 20)) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    out["/" + entry.path().filename().string()] = {std::move(content), type->second};
  }
  if (!out.count("/index.html")) throw BadInput{fmt::format("--assets {}: no index.html", dir.string())};
  return out;
}

fs::path default_assets() {
  // Beside the program: build/bin/mavoid serves build/share/mavoid/cockpit.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return exe.parent_path().parent_path() / "share" / "mavoid" / "cockpit";
}

}  // namespace

void add_cockpit_options(CLI::App& app, CockpitOptions& o) {
  add_world_options(app, o.world);
  app.add_option("--scenario", o.scenario_file, "take the world and the flight constraints of a scenario (scenarios/*.yaml)");
  app.add_option("--mavlink", o.mavlink,
                 "the MAVLink endpoint: udpin:HOST:PORT listens for a vehicle (mavoid sim's default udpout:127.0.0.1:14550), "
                 "udpout:HOST:PORT sends to one")
      ->capture_default_str();
  app.add_option("--http", o.http, "serve the page on HOST:PORT (loopback unless another address is given)")->capture_default_str();
  app.add_option("--tlog", o.tlog, "record every frame of the link here (QGroundControl's .tlog; \"\" for none)")->capture_default_str();
  app.add_option("--replay", o.replay, "show a recorded link (.tlog) at its own pace instead of a live one");
  app.add_option("--assets", o.assets, "the page's folder (default: share/mavoid/cockpit beside the program)");
  app.add_option("--duration", o.duration_s, "stop after this many wall-clock seconds")->check(CLI::Range(0.1, 1e7));
  app.add_option("--turn-radius", o.turn_radius_m, "the turn radius plans are made with, m (default: the scenario's, else 50)");
  app.add_option("--altitude", o.altitude_m, "the altitude plans are flown at, m (default: the aircraft's)");
  app.add_option("--clearance", o.clearance_m, "the clearance plans keep from the map, m (default: the scenario's, else 5)");
  app.add_option("--max-iterations", o.max_iterations, "the planner's budget for a plan from the page")
      ->check(CLI::Range(100, 10000000))->capture_default_str();
  app.add_option("--seed", o.seed, "the planner's seed")->capture_default_str();
  app.add_flag("--quiet", o.quiet, "say nothing but errors");
}

int run_cockpit(const CockpitOptions& o, const CLI::App& cmd) {
  return run_command("cockpit", [&]() -> int {
    // The world and the plans' constraints: a scenario's, or the world options'.
    ground::WorldSources sources = world_sources(o.world);
    planning::PlannerParams planner;
    if (!o.scenario_file.empty()) {
      io::ScenarioLoad load = io::load_scenario(o.scenario_file);
      if (!load.ok()) throw BadInput{load.error};
      sources = ground::world_sources_of(*load.scenario);
      planner = load.scenario->planner;
    }
    if (cmd.count("--turn-radius")) planner.flight.turn_radius_m = *o.turn_radius_m;
    if (cmd.count("--clearance")) planner.flight.clearance_m = *o.clearance_m;
    if (cmd.count("--altitude")) planner.flight.altitude_m = *o.altitude_m;
    planner.max_iterations = o.max_iterations;
    planner.flight.mode = planning::AltitudeMode::kConstantAltitude;
    ground::CockpitParams params;
    params.planner = planner;
    params.planner_seed = o.seed;
    if (std::string why = ground::validate(params); !why.empty()) throw BadInput{why};
    const HostPort http = parse_http(o.http);
    std::string error;
    std::optional<UdpEndpoint> endpoint;
    if (o.replay.empty()) {
      endpoint = parse_udp_endpoint(o.mavlink, error);
      if (!endpoint) throw BadInput{"--mavlink " + error};
    }
    std::optional<io::TlogRead> replay;
    if (!o.replay.empty()) {
      replay = io::read_tlog(o.replay);
      if (!replay->ok()) throw BadInput{"--replay " + replay->error};
      if (replay->records.empty()) throw BadInput{fmt::format("--replay {}: no MAVLink frames in it", o.replay)};
    }
    const auto assets = load_assets(o.assets.empty() ? default_assets() : fs::path(o.assets));

    ground::LoadedWorld lw = ground::load_world(sources);
    if (!lw.error.empty()) throw BadInput{lw.error};
    const world::World& w = *lw.world;
    const world::LocalFrame frame(w.origin() ? *w.origin() : ground::kDefaultOrigin);
    // The world the page draws, with the origin the cockpit converts positions about (the
    // default one when the world has none), so that the page and a vehicle can place it.
    json world_json = json::parse(io::world_to_json(w, lw.generator));
    world_json["origin"] = {{"lat_deg", frame.origin().lat_deg}, {"lon_deg", frame.origin().lon_deg}, {"alt_m", frame.origin().alt_m}};
    // The page draws the terrain from a sampled view; the raster's posts (millions for a real
    // DEM) and its placement lattice would only make every page load slow.
    if (json& terrain = world_json["terrain"]; terrain.is_object()) {
      terrain.erase("heights_m");
      if (terrain.contains("placement")) terrain["placement"].erase("nodes_uv");
    }
    world_json["terrain_view"] = ground::terrain_view(w);
    const std::string world_text = world_json.dump();

    std::optional<UdpLink> udp;
    if (endpoint) {
      try {
        udp.emplace(*endpoint);
      } catch (const std::runtime_error& e) {
        throw BadInput{fmt::format("--mavlink {}", e.what())};
      }
    }
    std::optional<io::TlogWriter> tlog;
    if (!o.tlog.empty() && !replay) {
      std::error_code ec;
      if (const fs::path parent = fs::path(o.tlog).parent_path(); !parent.empty()) fs::create_directories(parent, ec);
      tlog.emplace(o.tlog, &error);
      if (!error.empty()) throw BadInput{"--tlog " + error};
    }

    std::mutex core;  // the cockpit is single-threaded: every call under this
    ground::Cockpit cockpit(lw.planning_world(), frame, params);
    EventHub hub(4096);
    cockpit.on_event = [&](const json& e) { hub.publish(sse(e["type"].get<std::string>(), e.dump())); };
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

    httplib::Server server;
    server.new_task_queue = [] { return new httplib::ThreadPool(72); };  // 50 pages streaming, and their requests
    server.set_payload_max_length(64 * 1024);
    server.set_read_timeout(5, 0);
    server.set_write_timeout(5, 0);
    server.set_keep_alive_max_count(100);
    // An idle kept-alive connection holds its worker this long, and stopping waits for it.
    server.set_keep_alive_timeout(1);
    auto json_reply = [](httplib::Response& res, const json& j, int status = 200) {
      res.status = status;
      res.set_header("Cache-Control", "no-store");
      res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
    };
    server.Get("/api/world", [&](const httplib::Request&, httplib::Response& res) {
      res.set_content(world_text, "application/json");
    });
    server.Get("/api/state", [&](const httplib::Request&, httplib::Response& res) {
      std::lock_guard<std::mutex> lock(core);
      json_reply(res, cockpit.state(now_s()));
    });
    server.Get("/api/history", [&](const httplib::Request&, httplib::Response& res) {
      std::lock_guard<std::mutex> lock(core);
      json_reply(res, cockpit.history());
    });
    server.Post("/api/request", [&](const httplib::Request& req, httplib::Response& res) {
      const json body = json::parse(req.body, nullptr, false);
      if (body.is_discarded()) return json_reply(res, {{"ok", false}, {"error", "the request is not JSON"}}, 400);
      if (replay) return json_reply(res, {{"ok", false}, {"error", "replaying a recorded link: nothing can be sent"}}, 409);
      std::lock_guard<std::mutex> lock(core);
      const json answer = cockpit.request(body, now_s());
      json_reply(res, answer, answer.value("ok", false) ? 200 : 422);
    });
    server.Get("/api/events", [&](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      auto cursor = std::make_shared<std::uint64_t>(hub.last());
      auto first = std::make_shared<bool>(true);
      res.set_chunked_content_provider("text/event-stream", [&, cursor, first](std::size_t, httplib::DataSink& sink) {
        if (*first) {
          *first = false;
          std::string hello;
          {
            std::lock_guard<std::mutex> lock(core);
            hello = sse("history", cockpit.history().dump()) + sse("state", cockpit.state(now_s()).dump());
          }
          return sink.write(hello.data(), hello.size());
        }
        if (hub.closed() || g_stop) {
          sink.done();
          return true;
        }
        bool behind = false;
        const std::vector<std::string> events = hub.after(*cursor, std::chrono::milliseconds(1000), behind);
        std::string out;
        if (behind) {
          std::lock_guard<std::mutex> lock(core);
          out += sse("history", cockpit.history().dump());  // it missed some: start again from here
        }
        for (const std::string& e : events) out += e;
        if (out.empty()) out = ": keep-alive\n\n";
        return sink.is_writable() && sink.write(out.data(), out.size());
      });
    });
    server.Get(R"(/[A-Za-z0-9_.\-]*)", [&](const httplib::Request& req, httplib::Response& res) {
      const auto it = assets.find(req.path == "/" ? "/index.html" : req.path);
      if (it == assets.end()) {
        res.status = 404;
        res.set_content("not found\n", "text/plain");
        return;
      }
      res.set_content(it->second.first, it->second.second);
    });
    // Debian's libcpp-httplib listens with a backlog of 5, compiled in: fifty pages opened at
    // once overflowed it, and a page whose connection was dropped twice came 3 s late (the
    // 50-page test failed so once). The listening socket is handed over before it is bound;
    // a second listen() on it after the bind sets a new backlog (Linux, listen(2)).
    socket_t listening = INVALID_SOCKET;
    server.set_socket_options([&listening](socket_t sock) {
      httplib::default_socket_options(sock);
      listening = sock;
    });
    if (!server.bind_to_port(http.host, http.port))
      throw BadInput{fmt::format("--http {}: cannot listen there (in use, or not an address of this machine)", o.http)};
    if (listening != INVALID_SOCKET && ::listen(listening, kHttpBacklog) != 0)
      throw std::runtime_error(fmt::format("--http {}: cannot listen with a backlog of {}", o.http, kHttpBacklog));
    std::thread http_thread([&] { server.listen_after_bind(); });

    // Ctrl-C ends the loop below, so that the .tlog is closed under its own name.
    const io::InterruptHandOff hand_off(g_stop);  // until the .tlog is closed, below
    if (!o.quiet)
      std::cerr << fmt::format("mavoid cockpit: open http://{}:{}/ ; {}; Ctrl-C stops it\n", http.host, http.port,
                               replay ? fmt::format("replaying {} ({} frames)", o.replay, replay->records.size())
                                      : fmt::format("vehicle link {}{}", o.mavlink,
                                                    tlog ? fmt::format(", recorded to {}", o.tlog) : std::string()));

    link::FrameParser parser;
    const auto wall_us = [] {
      return static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    };
    std::size_t replayed = 0;
    double next_state_s = 0.0;
    std::uint64_t last_positions = 0;
    for (std::uint64_t tick = 1; !g_stop; ++tick) {
      const double t = now_s();
      if (o.duration_s && t >= *o.duration_s) break;
      {
        std::lock_guard<std::mutex> lock(core);
        if (udp) {
          udp->receive([&](std::span<const std::uint8_t> d) {
            parser.feed_datagram(d, [&](const link::Frame& f) {
              cockpit.receive(f, t);
              if (tlog) tlog->write(wall_us(), f.view());
            });
          });
        } else if (replay) {
          // At the recording's own pace, from its first frame.
          const std::uint64_t first_us = replay->records.front().time_us;
          while (replayed < replay->records.size() &&
                 static_cast<double>(replay->records[replayed].time_us - first_us) * 1e-6 <= t) {
            parser.feed_datagram(replay->records[replayed].frame, [&](const link::Frame& f) { cockpit.receive(f, t); });
            ++replayed;
          }
        }
        cockpit.tick(t);
        for (const link::EncodedFrame& f : cockpit.outgoing()) {
          if (udp) udp->send(f.view());
          if (tlog) tlog->write(wall_us(), f.view());
        }
        cockpit.outgoing().clear();
        // The state goes out as soon as a new position came (the vehicle's 10 Hz), so that the
        // page lags the link by one tick, and at least once a second, so that the link's age
        // shows when it is lost. sent_ms: the wall clock (ms since the epoch) as it left, for the
        // page to measure its delay.
        if (cockpit.positions_heard() != last_positions || t >= next_state_s) {
          last_positions = cockpit.positions_heard();
          next_state_s = t + 1.0;
          json st = cockpit.state(t);
          st["sent_ms"] = static_cast<double>(wall_us() / 1000);
          hub.publish(sse("state", st.dump()));
        }
      }
      std::this_thread::sleep_until(t0 + tick * std::chrono::milliseconds(5));
    }
    hub.close();
    server.stop();
    http_thread.join();
    if (tlog) {
      std::string why;
      if (!tlog->close(&why)) throw BadInput{"--tlog " + why};
      if (!o.quiet) std::cerr << fmt::format("mavoid cockpit: recorded {} frames to {}\n", tlog->frames(), o.tlog);
    }
    return 0;
  });
}

}  // namespace mavoid::apps
