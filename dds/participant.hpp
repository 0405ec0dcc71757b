#pragma once
// DDS plumbing shared by sim_world, agent and ground_station: a participant
// with the transport the command line asks for, the embedded QoS profiles of
// idl/qos_profiles.xml, and small typed writer/reader wrappers. Each process's
// node class owns one Participant; the Participant owns and deletes every
// entity it created (the Fast DDS hello_world pattern).
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "dds/fault_injection.hpp"
#include "dds/safe_type.hpp"

namespace swarm::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a participant reaches its peers.
enum class Transport {
  // No mode uses shared memory or data sharing (why: Participant's constructor).
  kLocal,        // one host: UDPv4 on 127.0.0.1 with unicast discovery; no traffic off the host
  kUdpLoopback,  // the same wire as kLocal, named for fault injection (which forces it);
                 // interoperates with kLocal peers
  kLan,          // UDPv4 on all interfaces (processes that share an IP but not /dev/shm
                 // talk like any others), multicast
                 // discovery plus any --peers, or a Discovery Server: across machines
                 // or containers
};
Transport parse_transport(const std::string& text);  // "local" | "udp" | "lan"; throws std::invalid_argument
// "a.b.c.d:port" or "hostname:port" -> {IPv4 address, port}; throws
// std::invalid_argument naming the entry.
std::pair<std::string, std::uint16_t> parse_server_address(const std::string& text);
// An IPv4 address as given, or a host name resolved to its first IPv4 address; "" if neither.
std::string resolve_ipv4(const std::string& name);
std::string to_string(Transport transport);

// Whom a participant announces itself to in simple discovery (no Discovery
// Server), and which RTPS participant id (participantID: its ports,
// 7400 + 250 d + 10 + 2 id and + 11 + 2 id, docs/deployment.md) it takes.
// The swarm is a star: agents talk to the simulator and to the ground
// stations only. Hubs pin their ids, leaves announce to those ids only, and
// simple discovery does not relay, so no leaf ever learns of another: the
// discovery traffic grows with the number of processes, not its square.
enum class DiscoveryRole {
  kOpen,      // announces to every id 0..119 of the host (and the LAN's multicast group): finds
              // and is found by everyone. DDS tools, tests, benches; any id.
  kSimWorld,  // the simulator: id kSimWorldParticipantId
  kStation,   // a recorder or dashboard: the first free id of kStationParticipantIds
  kLeaf,      // an agent process: an id 0..kLastLeafParticipantId, announces to the hubs' ids
              // only (on 127.0.0.1, on each --peers host, or to the multicast group without
              // listening to it)
  kClient,    // a mission injection or console: a leaf that announces to sim_world's id alone
};
// Fixed ids, the top of the per-host range (id 120 would be the next domain's
// multicast port): auto-numbered participants of other programs start at 0
// and reach these only when 115 others run on the host.
constexpr int kSimWorldParticipantId = 119;
constexpr int kFirstStationParticipantId = 115;  // 115..118: up to four recorders / dashboards per host
constexpr int kLastStationParticipantId = 118;
constexpr int kLastLeafParticipantId = 114;      // leaves: 0..114, at most 115 per host and domain
DiscoveryRole parse_discovery_role(const std::string& text);  // "open" | "sim_world" | "station" | "leaf" | "client"
std::string to_string(DiscoveryRole role);

struct ParticipantOptions {
  int domain_id = 0;               // 0..232 (UDP port formula limit)
  std::string name = "swarm";      // participant name, shown by DDS tools
  Transport transport = Transport::kLocal;
  DiscoveryRole role = DiscoveryRole::kOpen;  // ignored with discovery_servers
  // kLan: unicast initial peers (IPv4 addresses or host names): a kOpen
  // participant announces to ids 0..31 of each, the other roles to the hubs' ids.
  std::vector<std::string> peers;
  // kLan: Fast DDS Discovery Server client of these servers ("IPv4:PORT"; the
  // i-th entry is server id i, as `fastdds discovery -i i` announces it)
  // instead of multicast simple discovery.
  std::vector<std::string> discovery_servers;
  FaultConfig faults;              // enabled: outbound user data is delayed / dropped
  // DDS Security: this participant's credentials folder (deploy/make_pki.sh's
  // DIR/<name>, dds/security.hpp); empty: no security. Checked before the
  // participant is created (SecurityError naming the bad file).
  std::string security_dir;
  // ROS 2's naming (--ros2-names, docs/interop.md): topic "rt/" + the IDL's
  // name, type swarm_msgs::msg::dds_::<Type>_ (the DDS names ROS 2 gives the
  // types of the swarm_msgs package, idl/ros2/swarm_msgs), so ROS 2 tools see
  // the swarm without a bridge. Every process of a swarm must agree (the names
  // differ, nothing matches otherwise). Not with security_dir: the permission
  // documents grant the swarm/... topic names.
  bool ros2_names = false;
};

// The DDS names a process uses for a topic of idl/swarm.idl and for a type
// (a fastddsgen name, e.g. swarm::msg::v1::SwarmState) under either naming.
std::string dds_topic_name(const std::string& idl_topic, bool ros2_names);
std::string dds_type_name(const std::string& idl_type, bool ros2_names);

// The SWARM_* environment variables are read by process/process_support.hpp.

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);  // throws DdsError
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of idl/swarm.idl named `name` (its kTopic* constant; under
  // ros2_names it is created as "rt/" + name). Registers the type on first use. PubSubType is a fastddsgen *PubSubType;
  // it is registered wrapped in SafePubSubType (dds/safe_type.hpp) so that a
  // malformed sample from a peer is refused instead of terminating the process.
  template <typename PubSubType>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    auto* safe = new SafePubSubType<PubSubType>();
    safe->setName(dds_type_name(safe->getName(), options_.ros2_names).c_str());
    fdds::TypeSupport type(safe);
    if (type.register_type(participant_) != ReturnOk()) throw DdsError("cannot register type " + type.get_type_name());
    return create_topic_locked(name, type.get_type_name());
  }

  // partition "": the default partition. Otherwise the endpoint belongs to a
  // publisher / subscriber of that one partition (one per partition name; a
  // reader's may be a wildcard, e.g. "vehicle_*").
  fdds::DataWriter* create_writer(fdds::Topic* topic, const std::string& profile,
                                  fdds::DataWriterListener* listener = nullptr, const std::string& partition = "");
  // A writer in several partitions at once (one publisher per set of names):
  // an agent process's command batch sits in the partitions of its vehicles.
  fdds::DataWriter* create_writer(fdds::Topic* topic, const std::string& profile, fdds::DataWriterListener* listener,
                                  const std::vector<std::string>& partitions);
  fdds::DataReader* create_reader(fdds::Topic* topic, const std::string& profile,
                                  fdds::DataReaderListener* listener = nullptr, const std::string& partition = "");
  // The partitions a remote writer announced in discovery, by its handle
  // (SampleInfo::publication_handle); nullopt while it is not (or no longer) known.
  std::optional<std::vector<std::string>> writer_partitions(const fdds::InstanceHandle_t& writer) const;
  void delete_writer(fdds::DataWriter* writer);
  void delete_reader(fdds::DataReader* reader);

  const ParticipantOptions& options() const { return options_; }
  // The RTPS participant id this participant's ports belong to (-1: not
  // checked: kOpen, or a Discovery Server client).
  int participant_id() const { return participant_id_; }
  // The names of the remote participants discovered so far (every one
  // counted once, also those gone since), from the participant's own
  // discovery callbacks. The destructor logs them (info level): "dds:
  // 'agent-3' (id 0) discovered 2 participants: ground_station, sim_world".
  std::vector<std::string> discovered_participants() const;
  bool secured() const { return !options_.security_dir.empty(); }
  fdds::DomainParticipant* raw() { return participant_; }
  // The publishers of the partitions writers were created in (tests change their QoS).
  std::vector<fdds::Publisher*> partition_publishers() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<fdds::Publisher*> out;
    for (auto& [name, p] : partition_publishers_) out.push_back(p);
    return out;
  }

 private:
  static ReturnCode ReturnOk();
  std::string creation_failure() const;
  fdds::Topic* create_topic_locked(const std::string& name, const std::string& type_name);

  class Directory;  // participant listener: remote writers' partitions, discovered participants
  // Creates participant_ for a role other than kOpen, on a verified id (throws DdsError).
  void create_with_pinned_ports(const fdds::DomainParticipantQos& qos);
  fdds::Publisher* publisher_for(const std::vector<std::string>& partitions);  // {}: the default one
  fdds::Subscriber* subscriber_for(const std::string& partition);

  ParticipantOptions options_;
  int participant_id_ = -1;
  std::unique_ptr<Directory> directory_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, fdds::Publisher*> partition_publishers_;
  std::map<std::string, fdds::Subscriber*> partition_subscribers_;
};

// A DataWriter of T, with a count of matched readers.
template <typename T, typename PubSubType>
class Writer : public fdds::DataWriterListener {
 public:
  Writer(Participant& participant, const std::string& topic, const std::string& profile,
         const std::string& partition = "")
      : participant_(participant) {
    writer_ = participant_.create_writer(participant_.topic<PubSubType>(topic), profile, this, partition);
  }
  Writer(Participant& participant, const std::string& topic, const std::string& profile,
         const std::vector<std::string>& partitions)
      : participant_(participant) {
    writer_ = participant_.create_writer(participant_.topic<PubSubType>(topic), profile, this, partitions);
  }
  ~Writer() override { participant_.delete_writer(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False if the sample was not sent. Never throws: Fast DDS can throw from
  // write() (its shared-memory paths threw
  // boost::interprocess::interprocess_exception when an interprocess lock
  // timed out; no process uses them now, the guard stays); many writes
  // run on DDS listener threads (lockstep answers), where an exception ends
  // the process. The sample counts as lost, which every stream tolerates
  // (lockstep resends the tick).
  bool write(T& sample) {
    try {
      return writer_->write(&sample);
    } catch (const std::exception& e) {
      if (write_failures_.fetch_add(1) == 0)
        spdlog::error("DDS write on {} failed: {} (counted; further failures are not logged)",
                      writer_->get_topic()->get_name(), e.what());
      return false;
    }
  }
  int matched() const { return matched_.load(); }
  // Reliable writers: block until every matched reader acknowledged, or timeout.
  bool wait_for_acknowledgments(double timeout_s) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout_s)) == ReturnCode::RETCODE_OK;
  }
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count);
  }

 private:
  Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> write_failures_{0};  // only the first is logged
};

// A DataReader of T calling `on_sample` for every valid sample, on a Fast DDS
// listener thread. `on_liveliness` (optional) gets the alive writer count;
// `on_writer` (optional) is told of each writer by handle (SampleInfo's
// publication_handle): `alive` true when it matched or regained liveliness,
// false when it unmatched or lost liveliness (a killed or stopped process).
template <typename T, typename PubSubType>
class Reader : public fdds::DataReaderListener {
 public:
  using SampleCallback = std::function<void(const T&, const fdds::SampleInfo&)>;
  using CountCallback = std::function<void(int)>;
  using WriterCallback = std::function<void(const fdds::InstanceHandle_t& writer, bool alive)>;
  Reader(Participant& participant, const std::string& topic, const std::string& profile, SampleCallback on_sample,
         CountCallback on_liveliness = nullptr, WriterCallback on_writer = nullptr, const std::string& partition = "")
      : participant_(participant),
        on_sample_(std::move(on_sample)),
        on_liveliness_(std::move(on_liveliness)),
        on_writer_(std::move(on_writer)) {
    reader_ = participant_.create_reader(participant_.topic<PubSubType>(topic), profile, this, partition);
  }
  ~Reader() override { participant_.delete_reader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const { return matched_.load(); }

  // A sample SafePubSubType refused (malformed payload) is the default T. Fast
  // DDS 2.9.1 does not return it from take_next_sample; should a version hand
  // it on, it is dropped and counted here. No real sample equals the default:
  // every message carries a revision, vehicle id, epoch or wall stamp != 0.
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    for (;;) {
      // A malformed sample (bytes from a peer that are not this type, or cut
      // short) makes fastcdr throw out of take: count it as refused and go on,
      // rather than let the exception end the process on a DDS thread.
      try {
        if (reader->take_next_sample(&sample_, &info) != ReturnCode::RETCODE_OK) break;
      } catch (const std::exception&) {
        refused_count_.fetch_add(1);
        break;  // the next on_data_available takes up what is left
      }
      if (!info.valid_data) continue;
      if (sample_ == refused_) {
        refused_count_.fetch_add(1);
        continue;
      }
      // Nothing may escape into the DDS thread (std::terminate): a callback
      // that throws loses this sample, the process goes on.
      try {
        on_sample_(sample_, info);
      } catch (const std::exception& e) {
        if (callback_failures_.fetch_add(1) == 0)
          spdlog::error("handling a sample of {} failed: {} (counted; further failures are not logged)",
                        reader->get_topicdescription()->get_name(), e.what());
      }
    }
  }
  // Malformed samples dropped (see on_data_available).
  std::uint64_t refused() const { return refused_count_.load(); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
    if (on_writer_ && status.current_count_change != 0)
      on_writer_(status.last_publication_handle, status.current_count_change > 0);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    if (on_liveliness_) on_liveliness_(status.alive_count);
    if (on_writer_ && (status.alive_count_change != 0 || status.not_alive_count_change != 0))
      on_writer_(status.last_publication_handle, status.alive_count_change > 0);
  }

 private:
  Participant& participant_;
  SampleCallback on_sample_;
  CountCallback on_liveliness_;
  WriterCallback on_writer_;
  fdds::DataReader* reader_ = nullptr;
  T sample_;  // reused: only the listener thread touches it
  const T refused_{};  // what SafePubSubType leaves in sample_ for a malformed payload
  std::atomic<std::uint64_t> refused_count_{0};
  std::atomic<std::uint64_t> callback_failures_{0};  // only the first is logged
  std::atomic<int> matched_{0};
};

// Wall clock in ns (CLOCK_REALTIME), for message stamps.
std::int64_t wall_clock_ns();

}  // namespace swarm::dds
