// A peer that sends malformed payloads must not take a process down
// (dds/safe_type.hpp). Unit part: the generated deserializer throws for the
// two payloads, SafePubSubType refuses them and resets the sample. Functional
// part: a raw writer on swarm/mission/goal (one process, real DDS over UDP on
// 127.0.0.1, domain 150) sends them to a MissionListener, which survives and
// takes the next valid revision.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include <fastcdr/exceptions/BadParamException.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/mission_channel.hpp"
#include "dds/participant.hpp"
#include "dds/safe_type.hpp"
#include "dds/translators.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

namespace swarm::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
constexpr int kDomain = 150;

std::vector<std::uint8_t> serialized_goal(std::uint64_t revision, double x, double y) {
  msg::Goal g;
  g.revision(revision);
  g.x(x);
  g.y(y);
  g.active(true);
  msg::GoalPubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&g)());
  EXPECT_TRUE(type.serialize(&g, &payload));
  return {payload.data, payload.data + payload.length};
}

// `active` (the last octet) = 2: fastcdr throws "Unexpected byte value in Cdr::deserialize(bool)".
std::vector<std::uint8_t> goal_with_bad_bool(std::uint64_t revision) {
  auto bytes = serialized_goal(revision, 1.0, 1.0);
  bytes.back() = 2;
  return bytes;
}

// Encapsulation kind 0x00ff: fastcdr throws "Unexpected CDR type received in Cdr::read_encapsulation".
std::vector<std::uint8_t> goal_with_bad_encapsulation(std::uint64_t revision) {
  auto bytes = serialized_goal(revision, 1.0, 1.0);
  bytes[0] = 0x00;
  bytes[1] = 0xff;
  return bytes;
}

SerializedPayload_t payload_of(const std::vector<std::uint8_t>& bytes) {
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

TEST(SafePubSubType, GeneratedDeserializerThrowsWhereTheSafeOneRefuses) {
  for (const auto& bytes : {goal_with_bad_bool(7), goal_with_bad_encapsulation(8)}) {
    {
      msg::GoalPubSubType plain;
      msg::Goal g;
      SerializedPayload_t p = payload_of(bytes);
      // What Fast DDS 2.9 runs inside take_next_sample, uncaught: std::terminate.
      EXPECT_THROW(plain.deserialize(&p, &g), eprosima::fastcdr::exception::BadParamException);
    }
    SafePubSubType<msg::GoalPubSubType> safe;
    msg::Goal g;
    g.revision(99);  // stale content of a reused sample must not survive
    SerializedPayload_t p = payload_of(bytes);
    EXPECT_FALSE(safe.deserialize(&p, &g));
    EXPECT_EQ(g, msg::Goal{}) << "a refused payload resets the sample";
    EXPECT_EQ(safe.rejected(), 1u);
  }
  SafePubSubType<msg::GoalPubSubType> safe;
  msg::Goal g;
  SerializedPayload_t p = payload_of(serialized_goal(3, 2.5, -1.0));
  ASSERT_TRUE(safe.deserialize(&p, &g));
  EXPECT_EQ(g.revision(), 3u);
  EXPECT_EQ(g.x(), 2.5);
  EXPECT_TRUE(g.active());
}

// Found by fuzz/fuzz_samples: finite gains whose product overflows passed
// validation and turned every agent's command into NaN.
TEST(CheckSample, FormationWhosePairForceOverflowsIsRefused) {
  msg::Formation f;
  f.revision(2);
  f.member_ids({1, 2, 3});
  f.leader_id(1);
  std::vector<msg::FormationEdge> edges(1);
  edges[0].id_i(1);
  edges[0].id_j(2);
  edges[0].distance(2.0);
  f.edges(edges);
  f.collision_avoidance_distance(1.0);
  f.gain_k(6.989e228);
  f.gain_b(6.08e247);
  const auto problems = check_sample(f, {1, 2, 3});
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("k * b"), std::string::npos) << problems.front();
  f.gain_k(1.4);
  f.gain_b(3.0);
  EXPECT_TRUE(check_sample(f, {1, 2, 3}).empty());
  f.gain_k(1e3);
  f.gain_b(1e3);  // k b = 1e6 m: the bound itself is allowed
  EXPECT_TRUE(check_sample(f, {1, 2, 3}).empty());
}

// Writes arbitrary bytes as samples of a topic: the type name is the real one,
// the serializer copies the payload verbatim.
struct RawSample {
  std::vector<std::uint8_t> bytes;
};
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const char* type_name) {
    setName(type_name);
    m_typeSize = 4096;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

bool eventually_equal(const std::atomic<int>& value, int wanted) {
  for (int i = 0; i < 200 && value.load() != wanted; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return value.load() == wanted;
}

TEST(HostileSamples, MissionListenerSurvivesMalformedGoalsAndTakesTheNextValidOne) {
  ParticipantOptions options;
  options.domain_id = kDomain;
  options.transport = Transport::kUdpLoopback;
  options.name = "victim";
  Participant victim(options);
  std::atomic<int> changes{0};
  auto listener = std::make_unique<MissionListener>(victim, std::vector<VehicleId>{1, 2, 3}, WorldLimits{},
                                                    [&changes] { ++changes; });
  // A plain reader of the topic next to it: it must see the valid goal only.
  std::atomic<int> delivered{0};
  Reader<msg::Goal, msg::GoalPubSubType> reader(victim, msg::kTopicGoal, msg::kQosMissionReader,
                                                [&delivered](const msg::Goal&, const fdds::SampleInfo&) { ++delivered; });

  options.name = "attacker";
  Participant attacker(options);
  const std::string goal_type = msg::GoalPubSubType().getName();  // the versioned name, swarm::msg::v1::Goal
  eprosima::fastdds::dds::TypeSupport raw(new RawType(goal_type.c_str()));
  ASSERT_EQ(raw.register_type(attacker.raw()), ReturnCode::RETCODE_OK);
  auto* topic = attacker.raw()->create_topic(msg::kTopicGoal, goal_type, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  auto* writer = attacker.create_writer(topic, msg::kQosMissionWriter);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  while (std::chrono::steady_clock::now() < until) {
    writer->get_publication_matched_status(status);
    if (status.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(status.current_count, 0) << "the goal reader never matched";

  auto send = [&](std::vector<std::uint8_t> bytes) {
    RawSample s{std::move(bytes)};
    ASSERT_TRUE(writer->write(&s));
    // Reliable: wait until the reader has it (and has deserialized it, or died trying).
    EXPECT_EQ(writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)), ReturnCode::RETCODE_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  };
  send(goal_with_bad_bool(7));
  send(goal_with_bad_encapsulation(8));
  EXPECT_EQ(listener->revisions().goal, 0u) << "a malformed goal was taken as a mission";
  send(serialized_goal(9, 1.5, -2.0));
  ASSERT_TRUE(listener->wait_for({0, 9, 0}, 10.0)) << "the valid goal after the malformed ones never arrived";
  const Mission m = listener->mission();
  ASSERT_TRUE(m.goal.has_value());
  EXPECT_EQ(m.goal->x(), 1.5);
  EXPECT_EQ(m.goal->y(), -2.0);
  EXPECT_EQ(changes.load(), 1) << "only the valid goal changed the mission";
  EXPECT_TRUE(eventually_equal(delivered, 1)) << "the reader delivered " << delivered.load() << " samples";
  // Fast DDS 2.9.1 itself skips a sample whose deserialize returned false;
  // dds::Reader's own check (refused()) catches it where a version does not.
  EXPECT_LE(reader.refused(), 2u);
  attacker.delete_writer(writer);
}

}  // namespace
}  // namespace swarm::dds
