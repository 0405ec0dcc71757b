#pragma once
// A `ground_station serve --port 0` process for tests: started, its port read
// from the line it prints, polled over HTTP (cpp-httplib's client).
#include <chrono>
#include <functional>
#include <memory>
#include <regex>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"

namespace swarm::test {

struct Dashboard {
  std::unique_ptr<Process> process;
  int port = -1;
  std::string log;

  Dashboard(const std::string& dir, int domain, std::vector<std::string> extra = {}, const std::string& name = "serve") {
    log = dir + "/" + name + ".log";
    std::vector<std::string> a{exe("ground_station/ground_station"), "--domain", std::to_string(domain)};
    for (auto& e : extra) a.push_back(e);
    a.push_back("serve");
    a.push_back("--port");
    a.push_back("0");
    process = std::make_unique<Process>(a, log);
    if (!wait_for_text(log, "dashboard: http://", 30.0)) return;
    std::smatch m;
    const std::string text = read_text(log);
    if (std::regex_search(text, m, std::regex("dashboard: http://127\\.0\\.0\\.1:([0-9]+)/"))) port = std::stoi(m[1]);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port) + "/"; }

  // GET /api/state until `good` holds (null json after timeout_s).
  nlohmann::json wait_state(const std::function<bool(const nlohmann::json&)>& good, double timeout_s) const {
    httplib::Client http("127.0.0.1", port);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      if (const auto r = http.Get("/api/state"); r && r->status == 200) {
        const auto j = nlohmann::json::parse(r->body, nullptr, false);
        if (!j.is_discarded() && good(j)) return j;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return nullptr;
  }
};

}  // namespace swarm::test
