// DDS Security (docs/security.md, label security): a swarm secured with
// deploy/make_pki.sh's credentials, attacked while it flies by participants
// without credentials and with the wrong ones; credentials refused at start;
// and the wire read for plaintext. Domains 184-199.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "tests/integration/process_harness.hpp"

namespace fs = std::filesystem;
using namespace swarm::test;

namespace {

// One PKI for every test of this file (make_pki.sh takes ~1 s), and one of another CA.
struct Pki {
  std::string dir, foreign;
  static const Pki& get() {
    static const Pki pki = [] {
      Pki p;
      const std::string base = scratch_dir("security_pki");
      p.dir = base + "/pki";
      p.foreign = base + "/foreign";
      for (const auto& d : {p.dir, p.foreign}) {
        const std::string cmd = "SWARM_BUILD_DIR='" + build_dir() + "' '" + source_dir() + "/deploy/make_pki.sh' '" +
                                scenario("paper_delta.yaml") + "' '" + d + "' > '" + d + ".log' 2>&1";
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_pki.sh failed: " + read_text(d + ".log"));
      }
      return p;
    }();
    return pki;
  }
  std::string of(const std::string& name) const { return dir + "/" + name; }
};

std::string exe_rogue() { return exe("tests/security/security_rogue"); }

// Runs a command to its end (60 s at most); returns its exit code, its output in `out`.
int run(std::vector<std::string> argv, const std::string& log, std::string* out = nullptr, double timeout_s = 60) {
  Process p(std::move(argv), log);
  const int code = p.wait(timeout_s);
  if (out) *out = read_text(log);
  return code;
}

void replace_in_file(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = read_text(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// A copy of participant `name`'s folder to tamper with.
std::string copy_of(const std::string& name, const std::string& dir, const std::string& as) {
  const std::string to = dir + "/" + as;
  fs::remove_all(to);
  fs::copy(Pki::get().of(name), to);
  return to;
}

}  // namespace

// Bad credentials stop a process before it joins: exit 2, one line naming the file.
TEST(Security, BadCredentialsAreRefusedAtStart) {
  const Pki& pki = Pki::get();
  const std::string dir = scratch_dir("security_refused");
  struct Case {
    std::string name, folder, file, reason;
  };
  std::vector<Case> cases;
  {  // permissions edited after signing: agent 1 grants itself every vehicle's command topic
    const std::string d = copy_of("agent_1", dir, "tampered_permissions");
    replace_in_file(d + "/permissions.p7s", "<topic>swarm/vehicle_1/command</topic>", "<topic>swarm/vehicle_*/command</topic>");
    cases.push_back({"tampered permissions", d, "permissions.p7s", "signature does not verify"});
  }
  {  // governance edited after signing: read access control off
    const std::string d = copy_of("agent_1", dir, "tampered_governance");
    replace_in_file(d + "/governance.p7s", "<enable_read_access_control>true", "<enable_read_access_control>false");
    cases.push_back({"tampered governance", d, "governance.p7s", "signature does not verify"});
  }
  {  // an identity made by another CA (its own consistent key and certificate)
    const std::string d = copy_of("agent_1", dir, "foreign_certificate");
    fs::copy_file(pki.foreign + "/agent_1/cert.pem", d + "/cert.pem", fs::copy_options::overwrite_existing);
    fs::copy_file(pki.foreign + "/agent_1/key.pem", d + "/key.pem", fs::copy_options::overwrite_existing);
    cases.push_back({"certificate of another CA", d, "cert.pem", "not signed by identity_ca.pem"});
  }
  {  // permissions signed by another permissions CA
    const std::string d = copy_of("agent_1", dir, "foreign_permissions");
    fs::copy_file(pki.foreign + "/agent_1/permissions.p7s", d + "/permissions.p7s", fs::copy_options::overwrite_existing);
    cases.push_back({"permissions of another CA", d, "permissions.p7s", "signature does not verify"});
  }
  {  // agent 2's permissions next to agent 1's certificate
    const std::string d = copy_of("agent_1", dir, "other_permissions");
    fs::copy_file(pki.of("agent_2") + "/permissions.p7s", d + "/permissions.p7s", fs::copy_options::overwrite_existing);
    cases.push_back({"another participant's permissions", d, "permissions.p7s", "no grant for CN=agent_1"});
  }
  {  // a key that is not the certificate's
    const std::string d = copy_of("agent_1", dir, "wrong_key");
    fs::copy_file(pki.of("agent_2") + "/key.pem", d + "/key.pem", fs::copy_options::overwrite_existing);
    cases.push_back({"key of another participant", d, "key.pem", "does not match cert.pem"});
  }
  {  // a certificate of the right CA that expired yesterday (openssl x509 -days -1)
    const std::string d = copy_of("agent_1", dir, "expired_certificate");
    const std::string ca = pki.dir + "/ca/identity_ca";
    const std::string cmd = "cd '" + d + "' && openssl ecparam -name prime256v1 -genkey -noout -out key.pem && "
                            "openssl req -new -key key.pem -subj /C=XX/O=quadswarm/CN=agent_1 -out cert.csr && "
                            "openssl x509 -req -in cert.csr -CA '" + ca + ".pem' -CAkey '" + ca + ".key' -CAcreateserial "
                            "-CAserial expired.srl -days -1 -out cert.pem > openssl.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(d + "/openssl.log");
    cases.push_back({"expired certificate", d, "cert.pem", "certificate expired on"});
  }
  cases.push_back({"no such folder", dir + "/missing", "missing", "not a credentials folder"});

  for (const auto& c : cases) {
    std::string out;
    const std::string log = dir + "/" + fs::path(c.folder).filename().string() + ".log";
    const int code = run({exe("agents/agent"), scenario("paper_delta.yaml"), "--id", "1", "--domain", "184", "--security", c.folder},
                         log, &out);
    EXPECT_EQ(code, 2) << c.name << ": " << out;
    EXPECT_NE(out.find(c.file), std::string::npos) << c.name << ": " << out;
    EXPECT_NE(out.find(c.reason), std::string::npos) << c.name << ": " << out;
    // One line: the reason, not a Fast DDS log dump.
    EXPECT_LE(std::count(out.begin(), out.end(), '\n'), 1) << c.name << ": " << out;
  }
  // The same check in every executable (process/ shared code), also through SWARM_SECURITY.
  std::string out;
  EXPECT_EQ(run({"/usr/bin/env", "SWARM_SECURITY=" + dir + "/tampered_permissions", exe("ground_station/ground_station"),
                 "--domain", "184", "goal", "--x", "1", "--y", "1"},
                dir + "/env_ground_station.log", &out),
            2) << out;
  EXPECT_NE(out.find("SWARM_SECURITY"), std::string::npos) << out;
  EXPECT_NE(out.find("permissions.p7s"), std::string::npos) << out;
  EXPECT_EQ(run({exe("sim_world/sim_world"), scenario("paper_delta.yaml"), "--domain", "184", "--security",
                 dir + "/foreign_certificate"},
                dir + "/sim_world.log", &out),
            2) << out;
  EXPECT_NE(out.find("cert.pem: not signed by identity_ca.pem"), std::string::npos) << out;
  // Good credentials with a discovery server: Fast DDS 2.9 would authenticate
  // no peer (docs/security.md), so the combination is refused in one line.
  EXPECT_EQ(run({exe("agents/agent"), scenario("paper_delta.yaml"), "--id", "1", "--domain", "184", "--security", pki.of("agent_1"),
                 "--discovery-server", "127.0.0.1:11811"},
                dir + "/discovery_server.log", &out),
            2) << out;
  EXPECT_NE(out.find("--discovery-server (or SWARM_DISCOVERY_SERVER) with --security"), std::string::npos) << out;
  EXPECT_LE(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

// While a secured swarm flies: who may do what. The flight has no set end
// (sim_world and the recorders run until stopped), so every attack meets a
// flying swarm however fast lockstep goes on this machine.
TEST(Security, OnlyWhoMay) {
  const Pki& pki = Pki::get();
  const std::string dir = scratch_dir("security_swarm");
  const int domain = 185;
  const std::string d = std::to_string(domain);
  Swarm swarm(dir, domain, scenario("paper_delta.yaml"));
  // 3 agents + the ground station + the observer read states before tick 0.
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "5", "--duration", "0", "--security", pki.of("sim_world"),
                   "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id, {"--security", pki.of("agent_" + std::to_string(id))});
  const std::string run_dir = dir + "/run", observed = dir + "/observed";
  // Both recorders end 5 s after the last state (the simulator stopped below).
  swarm.start_recorder(run_dir, {"--duration", "0", "--idle-timeout", "5", "--quiet", "--security", pki.of("ground_station")});
  Process observer({exe("ground_station/ground_station"), "--domain", d, "--security", pki.of("observer"), "record",
                    scenario("paper_delta.yaml"), "--run-dir", observed, "--duration", "0", "--idle-timeout", "5", "--quiet",
                    "--publish-mission", "never"},
                   dir + "/observer.log");
  ASSERT_TRUE(wait_for_sim_time(run_dir, 5.0, 90.0)) << read_text(dir + "/sim_world.log") << read_text(dir + "/ground_station.log");

  std::string out;
  // 1. The ground station's goal is applied.
  EXPECT_EQ(run({exe("ground_station/ground_station"), "--domain", d, "--wait", "30", "--security", pki.of("ground_station"),
                 "goal", "--x", "1.5", "--y", "2.5"},
                dir + "/gs_goal.log", &out),
            0) << out;
  EXPECT_NE(out.find("applied"), std::string::npos) << out;
  const double goal_time = last_state_time(run_dir);

  // 2. No credentials: sees nothing, and nobody reads what it writes.
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--seconds", "4", "listen"}, dir + "/rogue_listen.log", &out), 0) << out;
  EXPECT_NE(out.find("listen: 0 states received, 0 writers matched"), std::string::npos) << out;
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--seconds", "3", "goal", "--x", "9", "--y", "9"}, dir + "/rogue_goal.log", &out), 0)
      << out;
  EXPECT_NE(out.find("goal: "), std::string::npos) << out;
  EXPECT_NE(out.find(", 0 readers matched"), std::string::npos) << out;
  EXPECT_EQ(run({exe("ground_station/ground_station"), "--domain", d, "--wait", "5", "goal", "--x", "9", "--y", "9"},
                dir + "/plain_goal.log", &out),
            4) << out;  // "no running swarm found"

  // 3. agent_2's credentials: its own vehicle's topics only. Not vehicle 1's
  // command topic, not vehicle 1's view nor the whole swarm's states, not the goal.
  const std::string agent2 = pki.of("agent_2");
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "command", "--vehicle", "1"}, dir + "/agent2_vehicle1.log", &out),
            3) << out;
  EXPECT_NE(out.find("refused: not permitted to publish swarm/vehicle_1/command with"), std::string::npos) << out;
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "listen", "--view-of", "1"}, dir + "/agent2_view1.log", &out), 3)
      << out;
  EXPECT_NE(out.find("refused: not permitted to subscribe to swarm/vehicle_1/view with"), std::string::npos) << out;
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "listen"}, dir + "/agent2_states.log", &out), 3) << out;
  EXPECT_NE(out.find("refused: not permitted to subscribe to swarm/state with"), std::string::npos) << out;
  // Its own view it reads (the control for the two refusals above).
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "--seconds", "3", "listen", "--view-of", "2"},
                dir + "/agent2_view2.log", &out),
            0) << out;
  EXPECT_NE(out.find("listen: "), std::string::npos) << out;
  EXPECT_EQ(out.find("listen: 0 views"), std::string::npos) << out;
  // Nor a command batch, not even for its own vehicle: no agent may publish
  // swarm/command_batch (a secured swarm runs one vehicle per process).
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "command", "--vehicle", "2", "--batch"},
                dir + "/agent2_batch.log", &out),
            3) << out;
  EXPECT_NE(out.find("refused: not permitted to publish swarm/command_batch in partition vehicle_2"), std::string::npos) << out;
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "goal", "--x", "9", "--y", "9"}, dir + "/agent2_goal.log", &out), 3)
      << out;
  EXPECT_NE(out.find("refused: not permitted to publish swarm/mission/goal"), std::string::npos) << out;
  // What it may create, turned against vehicle 1: a writer on its own command
  // topic (swarm/vehicle_2/command) writes commands with vehicle_id 1 for 1 s
  // (sim_world refuses them: that topic is vehicle 2's), then its publisher
  // moves to partition vehicle_1 by a QoS change. Every grant allows any
  // partition, so no peer refuses the moved writer (refusing a matched one
  // cut a secured simulator off from part of the swarm in Fast DDS 2.9,
  // docs/security.md); it now matches no reader, and its topic is still
  // vehicle 2's. Vehicle 1 flies on (checked at the end), and the recorders
  // keep every tick.
  EXPECT_EQ(run({exe_rogue(), "--domain", d, "--security", agent2, "--seconds", "4", "command", "--vehicle", "1", "--topic-of", "2",
                 "--switch-to", "vehicle_1"},
                dir + "/agent2_switch.log", &out, 90),
            0) << out;
  EXPECT_NE(out.find("matched before the switch: 1 readers"), std::string::npos) << out;
  EXPECT_NE(out.find("partition (none) -> vehicle_1: accepted"), std::string::npos) << out;
  EXPECT_NE(out.find(", 0 at the end"), std::string::npos) << out;

  // 4. The observer records but cannot inject.
  EXPECT_NE(run({exe("ground_station/ground_station"), "--domain", d, "--wait", "30", "--security", pki.of("observer"), "goal",
                 "--x", "9", "--y", "9"},
                dir + "/observer_goal.log", &out),
            0) << out;
  EXPECT_NE(out.find("not permitted to publish swarm/mission/"), std::string::npos) << out;

  // Still flying: settle after the goal (paper_delta: about 60 s), then stop.
  ASSERT_TRUE(swarm.sim->running()) << read_text(dir + "/sim_world.log");
  EXPECT_TRUE(wait_for_sim_time(run_dir, goal_time + 100.0, 240.0));
  swarm.sim->stop();  // writes its stats; the recorders then time out
  ASSERT_EQ(swarm.recorder->wait(60.0), 0) << read_text(dir + "/ground_station.log");
  EXPECT_EQ(observer.wait(60.0), 0) << read_text(dir + "/observer.log");
  const auto s = read_json(run_dir + "/summary.json");
  EXPECT_DOUBLE_EQ(s["goal"][0].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(s["goal"][1].get<double>(), 2.5);
  const std::string mission = read_text(run_dir + "/mission.csv");
  EXPECT_NE(mission.find(",goal,2,1.5,2.5"), std::string::npos) << mission;
  EXPECT_EQ(mission.find(",9,9"), std::string::npos) << mission;
  // Vehicle 1 flew on its own agent's commands: no collision, the formation held.
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_TRUE(s["settled"].get<bool>()) << s.dump();
  for (const auto& p : s["pairs"]) EXPECT_NEAR(p["distance_m"].get<double>(), 2.0, 0.1) << p.dump();
  // The rogue's commands for vehicle 1 reached the simulator on vehicle 2's
  // topic and were refused there (100 Hz for 1 s before the switch).
  const auto stats = read_json(dir + "/sim_stats.json");
  EXPECT_GT(stats["commands_refused_foreign_partition"].get<int>(), 0) << stats.dump();
  // The observer has the whole run: every state tick the ground station has
  // (lockstep waits for both recorders' acknowledgements).
  const auto o = read_json(observed + "/summary.json");
  EXPECT_EQ(o["state_samples"], s["state_samples"]) << o.dump();
  EXPECT_EQ(o["state_ticks_missed"].get<int>(), 0) << o.dump();
  EXPECT_GT(s["state_samples"].get<double>(), 10000);
}

// The signed-only level (make_pki.sh --level sign) flies like the encrypted
// one: no sample lost to the crypto plugin (Fast DDS 2.9's payload-level SIGN
// failed to decode thousands of samples per run; make_pki.sh signs submessages).
TEST(Security, SignedLevelFlies) {
  const std::string dir = scratch_dir("security_signed");
  const std::string cmd = "SWARM_BUILD_DIR='" + build_dir() + "' '" + source_dir() + "/deploy/make_pki.sh' '" +
                          scenario("paper_delta.yaml") + "' '" + dir + "/pki' --level sign > '" + dir + "/make_pki.log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir + "/make_pki.log");
  ASSERT_NE(read_text(dir + "/pki/governance.xml").find("<data_protection_kind>NONE"), std::string::npos);
  Swarm swarm(dir, 190, scenario("paper_delta.yaml"));
  swarm.start_sim({"--clock", "lockstep", "--min-state-readers", "4", "--duration", "60", "--security", dir + "/pki/sim_world",
                   "--stats", dir + "/sim_stats.json"});
  for (int id : {1, 2, 3}) swarm.start_agent(id, {"--security", dir + "/pki/agent_" + std::to_string(id)});
  swarm.start_recorder(dir + "/run", {"--duration", "40", "--quiet", "--security", dir + "/pki/ground_station"});
  ASSERT_EQ(swarm.recorder->wait(240.0), 0) << read_text(dir + "/ground_station.log");
  EXPECT_EQ(swarm.sim->wait(120.0), 0) << read_text(dir + "/sim_world.log");
  const auto s = read_json(dir + "/run/summary.json");
  EXPECT_TRUE(s["complete"].get<bool>()) << s.dump();
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  for (const std::string log : {"sim_world.log", "agent_1.log", "agent_2.log", "agent_3.log", "ground_station.log"})
    EXPECT_EQ(read_text(dir + "/" + log).find("Error decoding"), std::string::npos) << log;
  // Lockstep: every tick answered by every agent (6001 ticks in 60 s, retransmissions aside).
  const auto stats = read_json(dir + "/sim_stats.json");
  for (const auto& [id, n] : stats["commands_received"].items()) EXPECT_GE(n.get<int>(), 6000) << id;
}

namespace {

// Every UDP payload on the loopback interface to the ports of `domain`
// (7400 + 250 d .. + 249), read through a raw packet socket while it runs.
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain) : low_(7400 + 250 * domain), high_(low_ + 249) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    // Every loopback frame of the machine passes this socket (the other tests'
    // swarms too); with the default ~200 KB buffer a loaded suite overflowed it
    // once and the plain flight's goal datagrams were among those dropped. As
    // root (this test needs it anyway) the buffer may exceed rmem_max.
    const int buffer_bytes = 32 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer_bytes, sizeof buffer_bytes);
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() { stop(); }
  bool ok() const { return fd_ >= 0; }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // Payloads captured, and how many contain `needle`; `except`: not counting
  // datagrams that contain that too.
  std::size_t packets() const { return payloads_.size(); }
  std::size_t containing(const std::string& needle, const std::string& except = "") const {
    std::size_t n = 0;
    for (const auto& p : payloads_)
      n += p.find(needle) != std::string::npos && (except.empty() || p.find(except) == std::string::npos);
    return n;
  }

 private:
  void loop() {
    std::vector<char> buffer(70000);
    while (running_) {
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) continue;
      // lo frames carry an Ethernet header (14 bytes, type IPv4), then IPv4, then UDP.
      if (n < 14 + 20 + 8 || buffer[12] != 0x08 || buffer[13] != 0x00) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buffer.data() + 14);
      if (ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ip_len = ip->ihl * 4u;
      const auto* udp = reinterpret_cast<const udphdr*>(buffer.data() + 14 + ip_len);
      const int port = ntohs(udp->dest);
      if (port < low_ || port > high_) continue;
      const std::size_t start = 14 + ip_len + 8;
      if (static_cast<std::size_t>(n) > start) payloads_.emplace_back(buffer.data() + start, static_cast<std::size_t>(n) - start);
    }
  }
  int low_, high_;
  int fd_ = -1;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::vector<std::string> payloads_;
};

struct WireResult {
  std::size_t packets = 0, handshakes = 0, topic_names = 0, goal_x = 0, goal_y = 0;
};

// A short lockstep flight over UDP on 127.0.0.1 with a goal of known
// coordinates injected, captured whole.
WireResult fly_and_capture(const std::string& name, int domain, const std::string& pki_dir) {
  const std::string dir = scratch_dir(name);
  auto sec = [&pki_dir](const std::string& who) {
    return pki_dir.empty() ? std::vector<std::string>{} : std::vector<std::string>{"--security", pki_dir + "/" + who};
  };
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  LoopbackCapture capture(domain);
  if (!capture.ok()) return {};
  Swarm swarm(dir, domain, scenario("paper_delta.yaml"));
  swarm.start_sim(with({"--clock", "lockstep", "--transport", "udp", "--min-state-readers", "4", "--duration", "0"}, sec("sim_world")));
  for (int id : {1, 2, 3}) swarm.start_agent(id, with({"--transport", "udp"}, sec("agent_" + std::to_string(id))));
  // --idle-timeout also counts from the recorder's start until it finds the
  // simulator: 10 s, as secured discovery under load took more than 3.
  swarm.start_recorder(dir + "/run", with({"--duration", "0", "--idle-timeout", "10", "--quiet", "--transport", "udp"}, sec("ground_station")));
  EXPECT_TRUE(wait_for_sim_time(dir + "/run", 2.0, 90.0)) << read_text(dir + "/sim_world.log");
  EXPECT_EQ(swarm.inject(with({"--transport", "udp", "goal", "--x", "2.71828", "--y", "-1.41421"}, sec("ground_station")), "goal.log"), 0)
      << read_text(dir + "/goal.log");
  // The goal reaches every reader, then its effect shows in the states.
  EXPECT_TRUE(wait_for_sim_time(dir + "/run", last_state_time(dir + "/run") + 5.0, 60.0));
  swarm.sim->stop();
  EXPECT_EQ(swarm.recorder->wait(60.0), 0) << read_text(dir + "/ground_station.log");
  capture.stop();
  const double x = 2.71828, y = -1.41421;
  WireResult r;
  r.packets = capture.packets();
  // The authentication handshake (class id DDS:Auth:PKI-DH:1.0+Req/+Reply/
  // +Final) carries each side's certificate and signed permissions document
  // in clear, by DDS Security 1.1's design, and those name topics: counted
  // apart. Everything else (discovery, liveliness, samples) must name none.
  const std::string handshake = "DDS:Auth:PKI-DH:1.0+";
  r.handshakes = capture.containing(handshake);
  for (const char* topic : {"swarm/state", "swarm/vehicle_", "swarm/mission/goal", "swarm/agent_status", "swarm/world_info"})
    r.topic_names += capture.containing(topic, handshake);
  r.goal_x = capture.containing(std::string(reinterpret_cast<const char*>(&x), sizeof x));
  r.goal_y = capture.containing(std::string(reinterpret_cast<const char*>(&y), sizeof y));
  return r;
}

}  // namespace

// Encrypted: no topic name and no coordinate of the injected goal in any
// datagram. The same flight without security shows both (the capture works).
TEST(Security, NoPlaintextOnTheWire) {
  if (::geteuid() != 0) GTEST_SKIP() << "a raw packet socket needs root (CAP_NET_RAW)";
  const WireResult plain = fly_and_capture("security_wire_plain", 186, "");
  ASSERT_GT(plain.packets, 100u);
  EXPECT_GT(plain.topic_names, 0u);
  EXPECT_GT(plain.goal_x, 0u);
  EXPECT_GT(plain.goal_y, 0u);
  const WireResult secured = fly_and_capture("security_wire_secured", 187, Pki::get().dir);
  ASSERT_GT(secured.packets, 100u);
  EXPECT_GT(secured.handshakes, 0u);  // it was a secured flight
  EXPECT_EQ(secured.topic_names, 0u);
  EXPECT_EQ(secured.goal_x, 0u);
  EXPECT_EQ(secured.goal_y, 0u);
}
