// The wire format of idl/swarm.idl as a process presents it (label interop,
// DDS domain 84; docs/interop.md): the type names carry the contract version
// (or are ROS 2's with ros2_names), as a second, raw Fast DDS participant sees
// them in discovery, and every writer and reader a dds::Participant creates
// states data representation XCDR1, alone.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastrtps/utils/IPLocator.h>

#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

namespace swarm::dds {
namespace {

constexpr int kDomain = 84;
namespace rtps = eprosima::fastrtps::rtps;

struct Announced {
  std::string type_name;
  std::vector<fdds::DataRepresentationId_t> representation;
};

// Records the endpoints other participants announce, by topic name.
class Observer : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard<std::mutex> lock(mutex_);
    writers_[info.info.topicName().to_string()] = {info.info.typeName().to_string(), info.info.m_qos.representation.m_value};
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard<std::mutex> lock(mutex_);
    readers_[info.info.topicName().to_string()] = {info.info.typeName().to_string(), info.info.m_qos.representation.m_value};
  }
  // Waits until `writers` and `readers` topics are known; false on timeout.
  bool wait_for(std::size_t writers, std::size_t readers, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (writers_.size() >= writers && readers_.size() >= readers) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  std::map<std::string, Announced> writers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return writers_;
  }
  std::map<std::string, Announced> readers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return readers_;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, Announced> writers_, readers_;
};

// A plain Fast DDS participant on 127.0.0.1 with unicast discovery, as
// Transport::kUdpLoopback configures ours (so the two find each other).
class RawParticipant {
 public:
  explicit RawParticipant(Observer* observer) {
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    qos.name("observer");
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = 120;
    qos.transport().user_transports.push_back(udp);
    rtps::Locator_t loopback;
    loopback.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(loopback, "127.0.0.1");
    qos.wire_protocol().builtin.initialPeersList.push_back(loopback);
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loopback);
    qos.wire_protocol().default_unicast_locator_list.push_back(loopback);
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(kDomain, qos, observer,
                                                                                       fdds::StatusMask::none());
  }
  ~RawParticipant() {
    if (participant_) fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool ok() const { return participant_ != nullptr; }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
};

ParticipantOptions options(bool ros2_names) {
  ParticipantOptions o;
  o.domain_id = kDomain;
  o.transport = Transport::kUdpLoopback;
  o.name = "wire_format";
  o.ros2_names = ros2_names;
  return o;
}

// The contract version is in every type name (idl/swarm.idl:
// module v<kContractVersion>), as another participant sees it in discovery.
TEST(WireFormat, TypeNamesCarryTheContractVersion) {
  Observer observer;
  RawParticipant raw(&observer);
  ASSERT_TRUE(raw.ok());
  Participant participant(options(false));
  Writer<msg::SwarmState, msg::SwarmStatePubSubType> state(participant, msg::kTopicSwarmState, msg::kQosStreamWriter);
  MissionListener listener(participant, {1, 2, 3}, WorldLimits{});  // three reliable, transient-local readers
  ASSERT_TRUE(observer.wait_for(1, 3, 20.0)) << "the observer did not discover the endpoints";
  const auto writers = observer.writers();
  const auto readers = observer.readers();
  ASSERT_EQ(writers.count(msg::kTopicSwarmState), 1u);
  EXPECT_EQ(writers.at(msg::kTopicSwarmState).type_name, "swarm::msg::v" + std::to_string(msg::kContractVersion) + "::SwarmState");
  ASSERT_EQ(readers.count(msg::kTopicGoal), 1u);
  EXPECT_EQ(readers.at(msg::kTopicGoal).type_name, "swarm::msg::v2::Goal");
}

// Every writer and reader states data representation XCDR1, alone
// (before: an empty list, left to each side's default). What Fast DDS 2.9.1
// does with it was measured (docs/interop.md): it keeps the policy out of
// discovery (a raw observer sees an empty list) and out of its matching (a
// reader requesting only XCDR2 still matched our writers), so a remote peer
// applies the specification's default, XCDR1, the format we write; the
// statement holds the contract for a Fast DDS that carries it.
TEST(WireFormat, EveryWriterAndReaderStatesXcdr1Alone) {
  Participant participant(options(false));
  fdds::Topic* topic = participant.topic<msg::GoalPubSubType>(msg::kTopicGoal);
  fdds::Topic* state = participant.topic<msg::SwarmStatePubSubType>(msg::kTopicSwarmState);
  const std::vector<fdds::DataRepresentationId_t> xcdr1{fdds::XCDR_DATA_REPRESENTATION};
  for (const std::string& profile : {msg::kQosMissionWriter, msg::kQosEventWriter}) {
    fdds::DataWriter* w = participant.create_writer(topic, profile);
    EXPECT_EQ(w->get_qos().representation().m_value, xcdr1) << profile;
    participant.delete_writer(w);
  }
  fdds::DataWriter* w = participant.create_writer(state, msg::kQosStreamWriter, nullptr, "vehicle_1");  // a partition's publisher too
  EXPECT_EQ(w->get_qos().representation().m_value, xcdr1);
  participant.delete_writer(w);
  fdds::Topic* batch = participant.topic<msg::SwarmStateBatchPubSubType>(msg::kTopicStateBatch);
  w = participant.create_writer(batch, msg::kQosBatchWriter);
  EXPECT_EQ(w->get_qos().representation().m_value, xcdr1) << msg::kQosBatchWriter;
  participant.delete_writer(w);
  for (const std::string& profile : {msg::kQosMissionReader, msg::kQosEventReader, msg::kQosStreamReader, msg::kQosRecordReader,
                                     msg::kQosBatchReader}) {
    fdds::Topic* t = profile == msg::kQosMissionReader ? topic : profile == msg::kQosBatchReader ? batch : state;
    fdds::DataReader* r = participant.create_reader(t, profile);
    EXPECT_EQ(r->get_qos().type_consistency().representation.m_value, xcdr1) << profile;
    participant.delete_reader(r);
  }
}

// --ros2-names: topic rt/<name>, type swarm_msgs::msg::dds_::<Type>_, the same wire format.
TEST(WireFormat, Ros2NamesAreRos2sTopicAndTypeNames) {
  Observer observer;
  RawParticipant raw(&observer);
  ASSERT_TRUE(raw.ok());
  Participant participant(options(true));
  Writer<msg::SwarmState, msg::SwarmStatePubSubType> state(participant, msg::kTopicSwarmState, msg::kQosStreamWriter);
  Reader<msg::Goal, msg::GoalPubSubType> goal(participant, msg::kTopicGoal, msg::kQosMissionReader,
                                              [](const msg::Goal&, const fdds::SampleInfo&) {});
  ASSERT_TRUE(observer.wait_for(1, 1, 20.0));
  const auto writers = observer.writers();
  const auto readers = observer.readers();
  ASSERT_EQ(writers.count("rt/swarm/state"), 1u);
  EXPECT_EQ(writers.at("rt/swarm/state").type_name, "swarm_msgs::msg::dds_::SwarmState_");
  ASSERT_EQ(readers.count("rt/swarm/mission/goal"), 1u);
  EXPECT_EQ(readers.at("rt/swarm/mission/goal").type_name, "swarm_msgs::msg::dds_::Goal_");
}

TEST(WireFormat, Ros2NamesWithSecurityAreRefused) {
  ParticipantOptions o = options(true);
  o.security_dir = "/nonexistent";
  EXPECT_THROW(Participant p(o), DdsError);
}

}  // namespace
}  // namespace swarm::dds
