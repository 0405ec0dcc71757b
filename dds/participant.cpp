#include "dds/participant.hpp"

#include <chrono>
#include <cstdlib>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "swarm_msgs/topics.hpp"

namespace swarm::dds {
namespace {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Participant ids a loopback participant announces itself to. Unicast
// discovery needs a port per possible peer (7400 + 250 d + 10 + 2 id); 120
// covers a 100-vehicle swarm with one agent process each plus the simulator
// and ground stations.
constexpr std::uint32_t kLoopbackPeerRange = 120;

void load_profiles_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const std::string xml = swarm::msg::kQosProfilesXml;
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode::RETCODE_OK)
      throw DdsError("cannot load the embedded QoS profiles (idl/qos_profiles.xml)");
  });
}

Locator_t udp_locator(const std::string& address) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  return locator;
}

}  // namespace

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

ParticipantOptions options_from_environment(ParticipantOptions o) {
  if (const char* d = std::getenv("SWARM_DOMAIN")) o.domain_id = std::atoi(d);
  if (const char* t = std::getenv("SWARM_TRANSPORT")) o.transport = parse_transport(t);
  if (const char* p = std::getenv("SWARM_PEERS")) {
    std::stringstream ss(p);
    std::string item;
    while (std::getline(ss, item, ',')) if (!item.empty()) o.peers.push_back(item);
  }
  if (const char* f = std::getenv("SWARM_FAULTS")) o.faults = FaultConfig::parse(f);
  return o;
}

ReturnCode Participant::ReturnOk() { return ReturnCode::RETCODE_OK; }

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options_.domain_id < 0 || options_.domain_id > 232)
    throw DdsError("DDS domain id " + std::to_string(options_.domain_id) + " is out of range 0..232");
  load_profiles_once();
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options_.name);
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  auto& builtin = qos.wire_protocol().builtin;

  Transport mode = options_.transport;
  if (options_.faults.enabled() && mode == Transport::kLocal) {
    // Shared memory would bypass the fault layer: faults imply UDP only.
    mode = Transport::kUdpLoopback;
  }
  auto udp = std::make_shared<UDPv4TransportDescriptor>();
  if (mode != Transport::kLan) {
    // Loopback only, unicast discovery: nothing leaves 127.0.0.1.
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = kLoopbackPeerRange;
    builtin.initialPeersList.push_back(udp_locator("127.0.0.1"));
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1"));
    qos.wire_protocol().default_unicast_locator_list.push_back(udp_locator("127.0.0.1"));
    // A participant that joins a running swarm (a restarted agent, ground
    // station or simulator) often misses the one DATA(p) its peers send back
    // on first hearing it, and then only learns of each peer at that peer's
    // next periodic announcement: with Fast DDS' default period of 3 s a new
    // participant took 0.02 - 4.4 s to discover a running paper_delta
    // sim_world (12 joins); at 0.5 s every join took <= 0.47 s.
    // Cost: N participants send N x (120 + N) SPDP datagrams per period on
    // 127.0.0.1; 30 idle agent processes used ~0.09 core more than at 3 s.
    builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 500000000);
  }
  for (const auto& peer : options_.peers) builtin.initialPeersList.push_back(udp_locator(peer));
  if (options_.faults.enabled()) {
    fault_stats_ = std::make_shared<FaultStats>();
    transport.user_transports.push_back(make_fault_transport(options_.faults, udp, fault_stats_));
  } else {
    transport.user_transports.push_back(udp);
    // Local peers use shared memory (Fast DDS prefers it over UDP when both match).
    transport.user_transports.push_back(std::make_shared<SharedMemTransportDescriptor>());
  }

  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options_.domain_id), qos);
  if (!participant_) throw DdsError("cannot create a DDS participant on domain " + std::to_string(options_.domain_id));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
  spdlog::debug("dds: participant '{}' on domain {} via {}{}", options_.name, options_.domain_id, to_string(mode),
                options_.faults.enabled() ? " with faults " + options_.faults.to_string() : "");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::create_topic_locked(const std::string& name, const std::string& type_name) {
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

bool Participant::data_sharing_allowed() const {
  // Data sharing (zero-copy between processes on one host) bypasses every
  // transport, the fault layer included: only the pure shared-memory mode keeps it.
  return options_.transport != Transport::kUdpLoopback && !options_.faults.enabled();
}

fdds::DataWriter* Participant::create_writer(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataWriterListener* listener) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
    throw DdsError("unknown DataWriter QoS profile " + profile);
  if (!data_sharing_allowed()) qos.data_sharing().off();
  fdds::DataWriter* w = publisher_->create_datawriter(topic, qos, listener);
  if (!w) throw DdsError("cannot create writer on " + topic->get_name() + " with QoS profile " + profile);
  return w;
}

fdds::DataReader* Participant::create_reader(fdds::Topic* topic, const std::string& profile,
                                             fdds::DataReaderListener* listener) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
    throw DdsError("unknown DataReader QoS profile " + profile);
  if (!data_sharing_allowed()) qos.data_sharing().off();
  fdds::DataReader* r = subscriber_->create_datareader(topic, qos, listener);
  if (!r) throw DdsError("cannot create reader on " + topic->get_name() + " with QoS profile " + profile);
  return r;
}

void Participant::delete_writer(fdds::DataWriter* w) {
  if (w && publisher_) publisher_->delete_datawriter(w);
}

void Participant::delete_reader(fdds::DataReader* r) {
  if (r && subscriber_) subscriber_->delete_datareader(r);
}

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace swarm::dds
