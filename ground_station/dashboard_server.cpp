#include "ground_station/dashboard_server.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "dds/translators.hpp"
#include "ground_station/dashboard_assets.hpp"  // generated from ground_station/web/ (CMakeLists.txt)
#include "ground_station/dashboard_model.hpp"
#include "ground_station/injection.hpp"
#include "ground_station/mission_client.hpp"
#include "process/exit_code.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {
namespace {

using Clock = std::chrono::steady_clock;

double wall_seconds() {
  static const auto start = Clock::now();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The DDS side: readers beside MissionClient's on its participant. Callbacks
// only store the newest sample; the serve loop feeds the model at 50 Hz, so
// a 100 Hz state stream costs one metrics computation per 20 ms, not per tick.
class DashboardFeed {
 public:
  DashboardFeed(MissionClient& client) {
    auto& participant = client.participant();
    state_reader_ = std::make_unique<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>>(
        participant, msg::kTopicSwarmState, msg::kQosStreamReader, [this](const msg::SwarmState& s, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_state_ = s;
        });
    status_reader_ = std::make_unique<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>>(
        participant, msg::kTopicAgentStatus, msg::kQosStreamReader, [this](const msg::AgentStatus& s, const dds::fdds::SampleInfo&) {
          AgentHealth h;
          h.sim_time = s.sim_time();
          h.loop_period = s.loop_period();
          h.state_age = s.state_age();
          h.neighbours_lost = s.neighbours_lost();
          h.rejects = s.samples_rejected();
          h.overruns = s.overruns();
          h.failsafe_hold = s.failsafe_hold();
          h.received_wall_s = wall_seconds();
          std::lock_guard<std::mutex> lock(mutex_);
          statuses_[s.vehicle_id()] = h;
        });
    event_reader_ = std::make_unique<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>>(
        participant, msg::kTopicWorldEvent, msg::kQosEventReader, [this](const msg::WorldEvent& e, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (events_.size() < 10000) events_.push_back(e);
        });
  }
  ~DashboardFeed() {
    state_reader_.reset();
    status_reader_.reset();
    event_reader_.reset();
  }

  // Moves what arrived since the last call into the model.
  void feed(DashboardModel& model) {
    std::optional<msg::SwarmState> state;
    std::map<VehicleId, AgentHealth> statuses;
    std::deque<msg::WorldEvent> events;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state.swap(latest_state_);
      statuses.swap(statuses_);
      events.swap(events_);
    }
    const double now = wall_seconds();
    for (const auto& e : events) model.add_event(e.sim_time(), dds::world_event_kind(e.kind()), dds::describe(e), now);
    for (const auto& [id, h] : statuses) model.on_status(id, h);
    if (state)
      model.on_state(state->sim_time(), state->tick(), state->lockstep(), state->real_time_factor(), dds::snapshots_from_msg(*state), now);
  }

 private:
  std::mutex mutex_;
  std::optional<msg::SwarmState> latest_state_;
  std::map<VehicleId, AgentHealth> statuses_;
  std::deque<msg::WorldEvent> events_;
  std::unique_ptr<dds::Reader<msg::SwarmState, msg::SwarmStatePubSubType>> state_reader_;
  std::unique_ptr<dds::Reader<msg::AgentStatus, msg::AgentStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msg::WorldEvent, msg::WorldEventPubSubType>> event_reader_;
};

void reply(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body, "application/json");
}

// 25 states a second to each open page: smooth motion needs >= 20.
constexpr std::chrono::milliseconds kStreamPeriod{40};
// The agents' health goes with every 12th streamed state (about 2 a second,
// as often as the page rebuilds its table), the others carry "health": null.
constexpr int kStreamHealthEvery = 12;
// The model takes in what arrived at 50 Hz (DashboardFeed).
constexpr std::chrono::milliseconds kFeedPeriod{20};
// HTTP worker threads: each open page holds one (/api/stream).
constexpr int kWorkerThreads = 16;
constexpr std::size_t kMaxPayloadBytes = 1024 * 1024;
// Every reader's acknowledgement of a change (the CLI waits
// MissionClient::kAckTimeout_s): a page waits anyway, and a loaded machine
// (measured: load average 26 on 2 cores) can take longer than 3 s.
constexpr double kPageAckTimeout_s = 10.0;
// How long, and how often, to look for our own change in our own listener.
constexpr std::chrono::seconds kOwnRevisionWait{2};
constexpr std::chrono::milliseconds kOwnRevisionPoll{5};

bool is_loopback(const std::string& address) { return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost"; }

// The page's files, from ground_station/web/ (embedded).
void add_asset_routes(httplib::Server& server) {
  for (const auto& asset : web::kAssets) {
    const std::string body(asset.data, asset.size);
    const std::string type = asset.content_type;
    const std::string path = asset.path;
    server.Get(path == "/index.html" ? "/" : path, [body, type](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(body, type.c_str());
    });
    if (path == "/index.html")
      server.Get(path, [body, type](const httplib::Request&, httplib::Response& res) { res.set_content(body, type.c_str()); });
  }
}

// GET /api/...: what the model holds.
void add_read_routes(httplib::Server& server, DashboardModel& model, const std::atomic<bool>& stop) {
  server.Get("/api/state", [&](const httplib::Request&, httplib::Response& res) { reply(res, 200, model.state_json(wall_seconds())); });
  // Server-Sent Events: the state pushed every kStreamPeriod, so the page's
  // rate does not depend on a request's round trip; without velocities, with
  // the health in every kStreamHealthEvery-th state and the pair ids once per
  // change (StateParts). Each
  // open stream holds one of the server's worker threads (kWorkerThreads).
  server.Get("/api/stream", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    // On absolute deadlines: the time spent building and writing the state
    // does not stretch the period.
    auto next = std::make_shared<Clock::time_point>(Clock::now());
    auto sent = std::make_shared<std::uint64_t>(0);
    // The model's pairs_version starts at 0 with no pairs: the first state
    // with pairs carries their ids.
    auto pairs_sent = std::make_shared<std::uint64_t>(0);
    res.set_chunked_content_provider("text/event-stream", [&, next, sent, pairs_sent](std::size_t, httplib::DataSink& sink) {
      if (stop.load()) {
        sink.done();
        return true;
      }
      *next = std::max(*next + kStreamPeriod, Clock::now() - kStreamPeriod);
      std::this_thread::sleep_until(*next);
      const StateParts parts{false, (*sent)++ % kStreamHealthEvery == 0, pairs_sent.get()};
      const std::string event = "data: " + model.state_json(wall_seconds(), parts) + "\n\n";
      return sink.write(event.data(), event.size());  // false: the page went away
    });
  });
  server.Get("/api/mission", [&](const httplib::Request&, httplib::Response& res) { reply(res, 200, model.mission_json()); });
  server.Get("/api/history", [&](const httplib::Request&, httplib::Response& res) { reply(res, 200, model.history_json()); });
  server.Get("/api/events", [&](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t since = 0;
    if (req.has_param("since")) {
      const std::string text = req.get_param_value("since");
      try {
        std::size_t used = 0;
        since = std::stoull(text, &used);
        if (used != text.size() || text.empty() || text[0] == '-') throw std::invalid_argument("");
      } catch (const std::exception&) {
        return reply(res, 400, error_json("since must be a whole number >= 0"));
      }
    }
    reply(res, 200, model.events_json(since));
  });
}

// What POST /api/<verb> shares: the client, the model, one change at a time
// (each builds on the revision before it).
struct Injector {
  MissionClient& client;
  DashboardModel& model;
  const ServeOptions& options;
  int domain_id;
  std::mutex mutex;
};

void inject(Injector& in, const std::string& verb, const httplib::Request& req, httplib::Response& res) {
  if (req.body.size() > in.options.max_body_bytes)
    return reply(res, 400, error_json("the body is larger than " + std::to_string(in.options.max_body_bytes) + " bytes"));
  // A page of another site can POST text/plain without asking; JSON needs
  // a CORS preflight, which this server never grants.
  if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0)
    return reply(res, 400, error_json("the Content-Type must be application/json"));
  if (!in.client.read_only_reason().empty()) return reply(res, 403, error_json(in.client.read_only_reason()));
  if (!in.client.known_world())
    return reply(res, 503, error_json("no running swarm found on DDS domain " + std::to_string(in.domain_id) + " yet"));
  std::lock_guard<std::mutex> lock(in.mutex);
  TimelineEvent event;
  try {
    const Mission current = in.client.mission();
    event = injection_event(request_from_json(verb, req.body, current), current);  // as the CLI: same checks and messages
  } catch (const std::invalid_argument& e) {
    return reply(res, 400, error_json(e.what()));
  }
  const auto before = in.client.mission().revisions;
  const auto problems = in.client.inject(event, kPageAckTimeout_s);
  if (!problems.empty()) {
    in.model.add_event(in.model.sim_time(), "rejected", describe(event) + ": " + problems.front(), wall_seconds());
    return reply(res, 400, error_json("rejected: " + problems.front() + " (the swarm keeps its mission)", problems));
  }
  // Our own sample reaches our own listener: wait for it so that the
  // answer (and the next state) already carries the new revision.
  const auto until = Clock::now() + kOwnRevisionWait;
  while (in.client.mission().revisions == before && Clock::now() < until) std::this_thread::sleep_for(kOwnRevisionPoll);
  const Mission now = in.client.mission();
  in.model.set_mission(now, wall_seconds());
  nlohmann::json answer = {{"applied", describe(event)},
                           {"revisions", {{"formation", now.revisions.formation}, {"goal", now.revisions.goal}, {"obstacles", now.revisions.obstacles}}}};
  reply(res, 200, answer.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// Errors as JSON: an unknown page or API, a too large body, an exception of a handler.
void set_error_handlers(httplib::Server& server) {
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string message = res.status == 404 ? "no such page or API" : res.status == 413 ? "the body is too large" : "HTTP error";
    reply(res, res.status, error_json(message));
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("HTTP handler: {}", what);
    reply(res, 500, error_json(what));
  });
}

// The port bound (options.port, or any free one for 0); -1 if none could be.
int bind_port(httplib::Server& server, const ServeOptions& options) {
  if (options.port == 0) {
    const int port = server.bind_to_any_port(options.bind);
    return port < 0 ? -1 : port;
  }
  return server.bind_to_port(options.bind, options.port) ? options.port : -1;
}

// Until `stop`: the world, the mission and what the feed received into the model.
void feed_until_stopped(MissionClient& client, DashboardFeed& feed, DashboardModel& model, const std::atomic<bool>& stop) {
  bool had_world = false;
  while (!stop.load()) {
    if (const auto world = client.known_world()) {
      if (!had_world) spdlog::info("found the swarm '{}' ({} vehicles)", world->scenario, world->vehicles.size());
      had_world = true;
      model.set_world(*world);
    }
    const Mission mission = client.mission();
    if (mission.revisions.complete()) model.set_mission(mission, wall_seconds());
    feed.feed(model);
    if (!client.read_only_reason().empty()) model.set_controls(false, client.read_only_reason());
    else if (!had_world) model.set_controls(false, "no running swarm found yet");
    else model.set_controls(true, "");
    std::this_thread::sleep_for(kFeedPeriod);
  }
}

}  // namespace

int serve_dashboard(const dds::ParticipantOptions& dds_options, const ServeOptions& options, const std::atomic<bool>& stop) {
  // Read-only when the credentials grant no mission writer (the observer's).
  MissionClient client(dds_options, true);
  DashboardFeed feed(client);
  DashboardModel model(options.settle_tolerance);
  Injector injector{client, model, options, dds_options.domain_id, {}};

  httplib::Server server;
  server.new_task_queue = [] { return new httplib::ThreadPool(kWorkerThreads); };  // open pages hold one each (/api/stream)
  server.set_payload_max_length(kMaxPayloadBytes);  // beyond this httplib answers 413 itself
  server.set_keep_alive_max_count(1000);       // a polling page keeps its connection
  add_asset_routes(server);
  add_read_routes(server, model, stop);
  for (const InjectionVerb& verb : injection_verbs()) {
    const std::string name = verb.name;
    server.Post("/api/" + name, [&injector, name](const httplib::Request& req, httplib::Response& res) { inject(injector, name, req, res); });
  }
  set_error_handlers(server);

  const int port = bind_port(server, options);
  if (port < 0) {
    std::cerr << "ground_station: cannot listen on " << options.bind << ":" << options.port
              << " (address in use, or not an address of this machine)\n";
    return process::code(process::ExitCode::kUsage);
  }
  if (!is_loopback(options.bind))
    std::cerr << "ground_station: WARNING: serving on " << options.bind
              << ": anyone who can reach this machine on port " << port << " can watch and steer the swarm\n";
  std::thread http([&server] { server.listen_after_bind(); });
  const std::string host = options.bind == "0.0.0.0" ? "127.0.0.1" : options.bind;
  std::cout << "dashboard: http://" << (host.find(':') != std::string::npos ? "[" + host + "]" : host) << ":" << port << "/" << std::endl;
  spdlog::info("serving the dashboard on {}:{} (DDS domain {})", options.bind, port, dds_options.domain_id);
  feed_until_stopped(client, feed, model, stop);
  server.stop();
  http.join();
  spdlog::info("dashboard stopped");
  return 0;
}

}  // namespace swarm
