#pragma once
// `ground_station serve`: joins the DDS domain as a reader (any clock; a
// swarm already flying or started later), keeps a DashboardModel up to date
// and serves the embedded page (ground_station/web/) and the HTTP API of
// docs/dashboard.md. Changes from the page go through MissionClient, the
// same validation and publication as the CLI's goal / obstacle / formation /
// leader commands. It never acknowledges lockstep ticks: a dashboard does not
// hold the simulator back.
#include <atomic>
#include <memory>
#include <string>

#include "dds/participant.hpp"

namespace swarm {

struct ServeOptions {
  int port = 8080;                  // 0: any free port (printed)
  std::string bind = "127.0.0.1";   // address to listen on
  double settle_tolerance = 0.05;   // m, the plot's tolerance line
  std::size_t max_body_bytes = 16 * 1024;  // larger POST bodies: 400
};

// Runs until `stop`. Exit codes: 0 stopped, 2 cannot listen (address in use,
// bad address), 1 other errors. Prints "dashboard: http://ADDR:PORT/" once listening.
int serve_dashboard(const dds::ParticipantOptions& dds_options, const ServeOptions& options, const std::atomic<bool>& stop);

}  // namespace swarm
