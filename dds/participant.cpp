#include "dds/participant.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "dds/security.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm::dds {
namespace {

using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Participant ids a kOpen loopback participant announces itself to: every
// id of the host's range (7400 + 250 d + 10 + 2 id; id 120 is the next
// domain's multicast port).
constexpr std::uint32_t kLoopbackPeerRange = 120;
// The same for a kOpen participant's --peers on the LAN: Fast DDS' default (4)
// reaches only the first four processes of a peer host, and two hosts' fifth
// processes never met (deploy_netns_peers_crowded_hosts). 32 per host.
constexpr std::uint32_t kLanPeerRange = 32;
// The RTPS multicast group of simple discovery (Fast DDS' default).
constexpr const char* kDiscoveryMulticastGroup = "239.255.0.1";

void load_profiles_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const std::string xml = swarm::msg::kQosProfilesXml;
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode::RETCODE_OK)
      throw DdsError("cannot load the embedded QoS profiles (idl/qos_profiles.xml)");
  });
}

Locator_t udp_locator(const std::string& address, std::uint16_t port = 0) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  if (port != 0) locator.port = port;
  return locator;
}

// The wire format of idl/swarm.idl: XCDR1 only, stated in discovery rather than
// left to each side's default. Fast DDS 2.9 writes XCDR1 (plain CDR) for the
// @final types and cannot decode XCDR2. Stated explicitly, a peer that offers
// only XCDR2 (e.g. a Cyclone DDS writer of appendable types) is refused at
// matching (incompatible QoS, DataRepresentation) instead of sending samples
// every reader would drop; the XML profiles cannot set this policy in 2.9.
void pin_representation(fdds::DataRepresentationQosPolicy& policy) {
  policy.m_value.assign(1, fdds::XCDR_DATA_REPRESENTATION);
}

// The well-known ports (RTPS 2.2, 9.6.1.1, Fast DDS' defaults) of participant
// `id` on domain `domain`: metatraffic (discovery) and user data unicast.
std::uint16_t metatraffic_unicast_port(const fdds::DomainParticipantQos& qos, int domain, int id) {
  return static_cast<std::uint16_t>(qos.wire_protocol().port.getUnicastPort(static_cast<std::uint32_t>(domain),
                                                                           static_cast<std::uint32_t>(id)));
}
std::uint16_t user_unicast_port(const fdds::DomainParticipantQos& qos, int domain, int id) {
  const auto& port = qos.wire_protocol().port;
  return static_cast<std::uint16_t>(port.portBase + port.domainIDGain * static_cast<std::uint32_t>(domain) +
                                    port.offsetd3 + port.participantIDGain * static_cast<std::uint32_t>(id));
}

// The ids a participant of `role` may take, in the order it tries them.
std::vector<int> candidate_ids(DiscoveryRole role) {
  std::vector<int> ids;
  switch (role) {
    case DiscoveryRole::kSimWorld: ids = {kSimWorldParticipantId}; break;
    case DiscoveryRole::kStation:
      for (int id = kFirstStationParticipantId; id <= kLastStationParticipantId; ++id) ids.push_back(id);
      break;
    case DiscoveryRole::kLeaf:
    case DiscoveryRole::kClient: {
      // From an offset of the process id on, wrapping: agent processes
      // started at once mostly try different ids instead of all racing for 0.
      const int first = static_cast<int>(::getpid() % (kLastLeafParticipantId + 1));
      for (int k = 0; k <= kLastLeafParticipantId; ++k) ids.push_back((first + k) % (kLastLeafParticipantId + 1));
      break;
    }
    case DiscoveryRole::kOpen: break;
  }
  return ids;
}

// True if a UDP socket could bind address:port now (no SO_REUSEADDR, as
// Fast DDS binds unicast ports).
bool udp_port_free(const std::string& address, std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return true;  // cannot tell: let the participant try
  sockaddr_in where{};
  where.sin_family = AF_INET;
  where.sin_port = htons(port);
  ::inet_pton(AF_INET, address.c_str(), &where.sin_addr);
  const bool free = ::bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof where) == 0;
  ::close(fd);
  return free;
}

// The local ports of this process's IPv4 UDP sockets (its /proc/self/fd
// sockets looked up in /proc/self/net/udp); nullopt where /proc cannot tell.
// Fast DDS moves a port it cannot bind to another one without saying so;
// this is how a participant learns which ports it really has.
std::optional<std::set<std::uint16_t>> udp_ports_of_this_process() {
  std::set<std::string> inodes;
  std::error_code error;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", error)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), error).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::ifstream table("/proc/self/net/udp");
  if (error || !table) return std::nullopt;
  std::set<std::uint16_t> ports;
  std::string line;
  std::getline(table, line);  // header
  while (std::getline(table, line)) {
    // "sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid timeout inode ..."
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
    if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode)) continue;
    const auto colon = local.find(':');
    if (colon == std::string::npos || !inodes.count(inode)) continue;
    ports.insert(static_cast<std::uint16_t>(std::stoul(local.substr(colon + 1), nullptr, 16)));
  }
  return ports;
}

}  // namespace

DiscoveryRole parse_discovery_role(const std::string& text) {
  if (text == "open") return DiscoveryRole::kOpen;
  if (text == "sim_world") return DiscoveryRole::kSimWorld;
  if (text == "station") return DiscoveryRole::kStation;
  if (text == "leaf") return DiscoveryRole::kLeaf;
  if (text == "client") return DiscoveryRole::kClient;
  throw std::invalid_argument("unknown discovery role '" + text + "' (use open, sim_world, station, leaf or client)");
}

std::string to_string(DiscoveryRole role) {
  switch (role) {
    case DiscoveryRole::kOpen: return "open";
    case DiscoveryRole::kSimWorld: return "sim_world";
    case DiscoveryRole::kStation: return "station";
    case DiscoveryRole::kLeaf: return "leaf";
    case DiscoveryRole::kClient: return "client";
  }
  return "?";
}

Transport parse_transport(const std::string& t) {
  if (t == "local") return Transport::kLocal;
  if (t == "udp") return Transport::kUdpLoopback;
  if (t == "lan") return Transport::kLan;
  throw std::invalid_argument("unknown transport '" + t + "' (use local, udp or lan)");
}

std::string to_string(Transport t) {
  switch (t) {
    case Transport::kLocal: return "local";
    case Transport::kUdpLoopback: return "udp";
    case Transport::kLan: return "lan";
  }
  return "?";
}

std::string resolve_ipv4(const std::string& name) {
  Locator_t probe;
  if (IPLocator::isIPv4(name) && IPLocator::setIPv4(probe, name)) return name;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* result = nullptr;
  if (name.empty() || ::getaddrinfo(name.c_str(), nullptr, &hints, &result) != 0 || !result) return "";
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(result->ai_addr)->sin_addr, text, sizeof text);
  ::freeaddrinfo(result);
  return text;
}

std::pair<std::string, std::uint16_t> parse_server_address(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string name = text.substr(0, colon == std::string::npos ? text.size() : colon);
  const std::string port = colon == std::string::npos ? "" : text.substr(colon + 1);
  const std::string address = resolve_ipv4(name);
  const bool address_ok = !address.empty();
  const bool port_ok = !port.empty() && port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos &&
                       std::stoi(port) >= 1 && std::stoi(port) <= 65535;
  if (!address_ok || !port_ok)
    throw std::invalid_argument("discovery server '" + text +
                                "' is not ADDRESS:PORT with an IPv4 address or a resolvable host name (e.g. 10.0.0.5:11811)");
  return {address, static_cast<std::uint16_t>(std::stoi(port))};
}

std::string dds_topic_name(const std::string& idl_topic, bool ros2_names) {
  // ROS 2 prefixes the DDS topic of a ROS topic /a/b with "rt/" (topics; "rq/"
  // and "rr/" are services): swarm/state is /swarm/state to ROS 2.
  return ros2_names ? "rt/" + idl_topic : idl_topic;
}

std::string dds_type_name(const std::string& idl_type, bool ros2_names) {
  if (!ros2_names) return idl_type;
  // rosidl: message <Type> of package swarm_msgs is the DDS type
  // swarm_msgs::msg::dds_::<Type>_ (the contract version is not in ROS 2's
  // name; the package's version is, docs/interop.md).
  const auto colon = idl_type.rfind(':');
  return "swarm_msgs::msg::dds_::" + (colon == std::string::npos ? idl_type : idl_type.substr(colon + 1)) + "_";
}

ReturnCode Participant::ReturnOk() { return ReturnCode::RETCODE_OK; }

// The participant's listener. Records each remote writer's partitions (so a
// reader of several partitions can tell which one a sample came from:
// sim_world binds a command to its vehicle's partition).
class Participant::Directory : public fdds::DomainParticipantListener {
 public:

  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    const fdds::InstanceHandle_t handle(info.info.guid());
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      partitions_.erase(handle);
      return;
    }
    partitions_[handle] = info.info.m_qos.m_partition.names();
  }

  std::optional<std::vector<std::string>> partitions(const fdds::InstanceHandle_t& writer) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = partitions_.find(writer);
    if (it == partitions_.end()) return std::nullopt;
    return it->second;
  }

  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard<std::mutex> lock(mutex_);
    discovered_[fdds::InstanceHandle_t(info.info.m_guid)] = info.info.m_participantName.to_string();
  }

  std::vector<std::string> discovered() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> names;
    for (const auto& [guid, name] : discovered_) names.push_back(name);
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  mutable std::mutex mutex_;
  std::map<fdds::InstanceHandle_t, std::vector<std::string>> partitions_;
  std::map<fdds::InstanceHandle_t, std::string> discovered_;  // by GUID: a restarted process counts again
};

namespace {

// The transport a participant uses: the fault layer wraps the UDP transport
// of kUdpLoopback, so kLocal with faults is that.
Transport effective_transport(const ParticipantOptions& options) {
  if (options.faults.enabled() && options.transport == Transport::kLocal) return Transport::kUdpLoopback;
  return options.transport;
}

// kOpen, or a Discovery Server client (the server decides whom it meets).
bool open_discovery(const ParticipantOptions& options) {
  return options.role == DiscoveryRole::kOpen || !options.discovery_servers.empty();
}

// The discovery ports at `address` of the hubs a role announces to: the
// simulator's, and but for a client the stations'.
void add_hub_peers(eprosima::fastrtps::rtps::BuiltinAttributes& builtin, const fdds::DomainParticipantQos& qos,
                   const std::string& address, const ParticipantOptions& options) {
  const int first = options.role == DiscoveryRole::kClient ? kSimWorldParticipantId : kFirstStationParticipantId;
  for (int id = first; id <= kSimWorldParticipantId; ++id)
    builtin.initialPeersList.push_back(udp_locator(address, metatraffic_unicast_port(qos, options.domain_id, id)));
}

// The UDP transport and where discovery looks: loopback only unless kLan,
// plus the given peers. kOpen announces to every id of the host (and of each
// peer host); the other roles to the hubs' ids only.
void configure_udp(fdds::DomainParticipantQos& qos, UDPv4TransportDescriptor& udp, Transport mode,
                   const ParticipantOptions& options) {
  auto& builtin = qos.wire_protocol().builtin;
  const bool open = open_discovery(options);
  if (mode != Transport::kLan) {
    // Loopback only, unicast discovery: nothing leaves 127.0.0.1.
    udp.interfaceWhiteList.push_back("127.0.0.1");
    if (open) {
      udp.maxInitialPeersRange = kLoopbackPeerRange;
      builtin.initialPeersList.push_back(udp_locator("127.0.0.1"));
    } else {
      add_hub_peers(builtin, qos, "127.0.0.1", options);
    }
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1"));
    qos.wire_protocol().default_unicast_locator_list.push_back(udp_locator("127.0.0.1"));
    // A participant that joins a running swarm (a restarted agent, ground
    // station or simulator) often misses the one DATA(p) its peers send back
    // on first hearing it, and then only learns of each peer at that peer's
    // next periodic announcement: with Fast DDS' default period of 3 s a new
    // participant took 0.02 - 4.4 s to discover a running paper_delta
    // sim_world (12 joins); at 0.5 s every join took <= 0.47 s.
    // Cost: a leaf sends 5 SPDP datagrams per period (the hubs' ports), a hub
    // 5 + one per participant it knows (docs/deployment.md, "Discovery").
    builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 500000000);
  }
  if (mode == Transport::kLan && open && !options.peers.empty()) udp.maxInitialPeersRange = kLanPeerRange;
  for (const auto& peer : options.peers) {
    const std::string address = resolve_ipv4(peer);
    if (address.empty()) throw DdsError("peer '" + peer + "' is neither an IPv4 address nor a resolvable host name");
    if (open) builtin.initialPeersList.push_back(udp_locator(address));
    else add_hub_peers(builtin, qos, address, options);
  }
  if (mode == Transport::kLan && !open) {
    // Simple discovery on the LAN without multicast reaching everyone. A
    // leaf listens on unicast only (an explicit metatraffic locator: no
    // multicast one is added) and, without peers, announces to the group:
    // only the hubs (and kOpen participants) listen there, and they answer
    // by unicast. A hub keeps multicast, so hubs of several hosts meet.
    Locator_t group = udp_locator(kDiscoveryMulticastGroup);
    group.port = static_cast<std::uint32_t>(qos.wire_protocol().port.getMulticastPort(static_cast<std::uint32_t>(options.domain_id)));
    const bool hub = options.role == DiscoveryRole::kSimWorld || options.role == DiscoveryRole::kStation;
    if (!hub) builtin.metatrafficUnicastLocatorList.push_back(udp_locator("0.0.0.0"));
    if (hub ? !options.peers.empty() : options.peers.empty()) builtin.initialPeersList.push_back(group);
  }
}

void configure_discovery_servers(fdds::DomainParticipantQos& qos, Transport mode, const ParticipantOptions& options) {
  if (options.discovery_servers.empty()) return;
  if (mode != Transport::kLan) throw DdsError("--discovery-server needs --transport lan");
  // Fast DDS 2.9 client: each server is known by locator and GUID prefix;
  // `fastdds discovery -i N` uses the default prefix of id N.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  int server_id = 0;
  for (const auto& text : options.discovery_servers) {
    const auto [address, port] = parse_server_address(text);
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(server_id++, server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(udp_locator(address, port));
    discovery.m_DiscoveryServers.push_back(server);
  }
}

// Authentication, access control and crypto (dds/security.hpp). The files
// are checked first: Fast DDS would only log a bad one and return no participant.
void configure_security(fdds::DomainParticipantQos& qos, const ParticipantOptions& options) {
  if (options.security_dir.empty()) return;
  const Credentials credentials = check_credentials(options.security_dir);
  for (const auto& [name, value] : security_properties(credentials.files))
    qos.properties().properties().emplace_back(name, value);
  spdlog::debug("dds: secured as '{}' ({})", credentials.subject, credentials.encrypted ? "encrypted" : "signed");
}

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options, Transport mode) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<UDPv4TransportDescriptor>();
  configure_udp(qos, *udp, mode, options);
  configure_discovery_servers(qos, mode, options);
  if (options.faults.enabled()) {
    qos.transport().user_transports.push_back(make_fault_transport(options.faults, udp));
  } else {
    // UDP only, in every mode: no shared-memory transport and no data
    // sharing (create_writer / create_reader). Both keep interprocess
    // mutexes in /dev/shm, and a process killed while holding one (SIGKILL,
    // OOM) made every peer's later write to it throw "Interprocess mutex
    // timeout when locking ... owner died" for the rest of the run: agents'
    // commands never reached a restarted simulator, and under load such an
    // exception from a Fast DDS thread aborted processes. Across containers
    // /dev/shm is often not shared while the host id is, and Fast DDS then
    // uses the dead shared-memory path only. Over loopback UDP lockstep runs
    // as fast as with data sharing (docs/performance.md, "Transports").
    qos.transport().user_transports.push_back(udp);
  }
  configure_security(qos, options);
  return qos;
}

}  // namespace

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options_.domain_id < 0 || options_.domain_id > 232)
    throw DdsError("DDS domain id " + std::to_string(options_.domain_id) + " is out of range 0..232");
  if (options_.ros2_names && !options_.security_dir.empty())
    throw DdsError("ROS 2 names and DDS Security do not go together: the permission documents grant the swarm/... topics");
  load_profiles_once();
  const Transport mode = effective_transport(options_);
  const fdds::DomainParticipantQos qos = participant_qos(options_, mode);
  directory_ = std::make_unique<Directory>();
  if (open_discovery(options_)) {
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(options_.domain_id), qos, directory_.get(), fdds::StatusMask::none());
    if (!participant_) throw DdsError(creation_failure());
  } else {
    create_with_pinned_ports(qos);
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
  spdlog::debug("dds: participant '{}' on domain {} via {}, discovery {}{}{}{}", options_.name, options_.domain_id,
                to_string(mode), to_string(options_.role),
                participant_id_ >= 0 ? " as id " + std::to_string(participant_id_) : "",
                options_.discovery_servers.empty() ? "" : " (discovery server client)",
                options_.faults.enabled() ? " with faults " + options_.faults.to_string() : "");
}

std::string Participant::creation_failure() const {
  return "cannot create a DDS participant on domain " + std::to_string(options_.domain_id) +
         (options_.security_dir.empty() ? "" : " with the credentials of " + options_.security_dir +
                                                   " (Fast DDS' security log above)");
}

// Tries the role's ids in order: one whose two ports are free now, created
// without Fast DDS' silent move to other ports (mutation_tries 0), and kept
// if this process then holds exactly those ports. Another process may take
// a port between the check and the bind: the next id is tried then.
void Participant::create_with_pinned_ports(const fdds::DomainParticipantQos& base) {
  const std::string address = effective_transport(options_) == Transport::kLan ? "0.0.0.0" : "127.0.0.1";
  const int domain = options_.domain_id;
  int refused = 0;  // create_participant returned nothing: an id this process already uses, or worse
  for (const int id : candidate_ids(options_.role)) {
    const std::uint16_t meta = metatraffic_unicast_port(base, domain, id), user = user_unicast_port(base, domain, id);
    if (!udp_port_free(address, meta) || !udp_port_free(address, user)) continue;
    fdds::DomainParticipantQos qos = base;
    qos.wire_protocol().participant_id = id;
    qos.wire_protocol().builtin.mutation_tries = 0;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, directory_.get(),
                                               fdds::StatusMask::none());
    if (!participant_) {
      if (++refused == 3) throw DdsError(creation_failure());
      continue;
    }
    const auto ports = udp_ports_of_this_process();
    if (!ports || (ports->count(meta) && ports->count(user))) {
      participant_id_ = id;
      return;
    }
    factory->delete_participant(participant_);
    participant_ = nullptr;
  }
  const std::string ports = std::to_string(metatraffic_unicast_port(base, domain, kSimWorldParticipantId));
  switch (options_.role) {
    case DiscoveryRole::kSimWorld:
      throw DdsError("DDS participant id " + std::to_string(kSimWorldParticipantId) + " (the simulator's, UDP port " + ports +
                     ") of domain " + std::to_string(domain) +
                     " is taken on this host: another sim_world on this domain? (give this swarm another --domain)");
    case DiscoveryRole::kStation:
      throw DdsError("DDS participant ids " + std::to_string(kFirstStationParticipantId) + "-" +
                     std::to_string(kLastStationParticipantId) + " (recorders and dashboards) of domain " +
                     std::to_string(domain) + " are all taken on this host: at most " +
                     std::to_string(kLastStationParticipantId - kFirstStationParticipantId + 1) +
                     " ground stations per host and domain");
    default:
      throw DdsError("no free DDS participant id 0-" + std::to_string(kLastLeafParticipantId) + " of domain " +
                     std::to_string(domain) + " on this host: at most " + std::to_string(kLastLeafParticipantId + 1) +
                     " agent processes and clients per host and domain; put more on another host, or several "
                     "vehicles in one process (--ids, --agents-per-process; docs/deployment.md)");
  }
}

std::vector<std::string> Participant::discovered_participants() const { return directory_->discovered(); }

Participant::~Participant() {
  if (!participant_) return;
  const auto discovered = directory_->discovered();
  std::string names;
  for (const auto& name : discovered) names += (names.empty() ? "" : ", ") + name;
  spdlog::info("dds: '{}'{} discovered {} participant{}{}{}", options_.name,
               participant_id_ >= 0 ? " (id " + std::to_string(participant_id_) + ")" : "", discovered.size(),
               discovered.size() == 1 ? "" : "s", discovered.empty() ? "" : ": ", names);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::create_topic_locked(const std::string& name, const std::string& type_name) {
  fdds::Topic* t = participant_->create_topic(dds_topic_name(name, options_.ros2_names), type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

fdds::Publisher* Participant::publisher_for(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return publisher_;
  std::string key;
  for (const auto& name : partitions) key += (key.empty() ? "" : ",") + name;
  std::lock_guard<std::mutex> lock(mutex_);
  fdds::Publisher*& p = partition_publishers_[key];
  if (!p) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    for (const auto& name : partitions) qos.partition().push_back(name.c_str());
    p = participant_->create_publisher(qos);
    if (!p) throw DdsError("cannot create a DDS publisher in partition(s) " + key);
  }
  return p;
}

fdds::Subscriber* Participant::subscriber_for(const std::string& partition) {
  if (partition.empty()) return subscriber_;
  std::lock_guard<std::mutex> lock(mutex_);
  fdds::Subscriber*& s = partition_subscribers_[partition];
  if (!s) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    s = participant_->create_subscriber(qos);
    if (!s) throw DdsError("cannot create a DDS subscriber in partition " + partition);
  }
  return s;
}

std::optional<std::vector<std::string>> Participant::writer_partitions(const fdds::InstanceHandle_t& writer) const {
  return directory_->partitions(writer);
}

fdds::DataWriter* Participant::create_writer(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataWriterListener* listener, const std::string& partition) {
  return create_writer(topic, profile, listener,
                       partition.empty() ? std::vector<std::string>{} : std::vector<std::string>{partition});
}

fdds::DataWriter* Participant::create_writer(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataWriterListener* listener,
                                             const std::vector<std::string>& partitions) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
    throw DdsError("unknown DataWriter QoS profile " + profile);
  qos.data_sharing().off();  // why: the transport comment in the constructor
  pin_representation(qos.representation());
  fdds::DataWriter* w = publisher_for(partitions)->create_datawriter(topic, qos, listener);
  std::string where;
  for (const auto& name : partitions) where += (where.empty() ? " in partition " : ", ") + name;
  if (!w && secured())
    throw DdsError("not permitted to publish " + topic->get_name() + where + " with the credentials of " +
                   options_.security_dir + " (its permissions.p7s)");
  if (!w) throw DdsError("cannot create writer on " + topic->get_name() + " with QoS profile " + profile);
  return w;
}

fdds::DataReader* Participant::create_reader(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataReaderListener* listener, const std::string& partition) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
    throw DdsError("unknown DataReader QoS profile " + profile);
  qos.data_sharing().off();  // why: the transport comment in the constructor
  pin_representation(qos.type_consistency().representation);
  fdds::DataReader* r = subscriber_for(partition)->create_datareader(topic, qos, listener);
  if (!r && secured())
    throw DdsError("not permitted to subscribe to " + topic->get_name() + (partition.empty() ? "" : " in partition " + partition) +
                   " with the credentials of " + options_.security_dir + " (its permissions.p7s)");
  if (!r) throw DdsError("cannot create reader on " + topic->get_name() + " with QoS profile " + profile);
  return r;
}

// The owner is one of our publishers / subscribers (the default one or a
// partition's); Fast DDS hands it out const only.
void Participant::delete_writer(fdds::DataWriter* w) {
  if (w && w->get_publisher()) const_cast<fdds::Publisher*>(w->get_publisher())->delete_datawriter(w);
}

void Participant::delete_reader(fdds::DataReader* r) {
  if (r && r->get_subscriber()) const_cast<fdds::Subscriber*>(r->get_subscriber())->delete_datareader(r);
}

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace swarm::dds
