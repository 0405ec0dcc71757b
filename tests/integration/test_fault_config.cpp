// FaultConfig text format and the user-data port classification of the
// fault-injection transport (dds/fault_injection.hpp). No network.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "dds/fault_injection.hpp"

namespace swarm::dds {
namespace {

// RTPS well-known ports, default PortParameters (RTPS 2.3 section 9.6.1.1).
std::uint32_t domain_base(std::uint32_t domain) { return 7400 + 250 * domain; }
std::uint32_t metatraffic_multicast(std::uint32_t domain) { return domain_base(domain) + 0; }
std::uint32_t user_multicast(std::uint32_t domain) { return domain_base(domain) + 1; }
std::uint32_t metatraffic_unicast(std::uint32_t domain, std::uint32_t id) { return domain_base(domain) + 10 + 2 * id; }
std::uint32_t user_unicast(std::uint32_t domain, std::uint32_t id) { return domain_base(domain) + 11 + 2 * id; }

// The message of the std::invalid_argument thrown by parse, or "" if none.
std::string parse_error(const std::string& text) {
  try {
    FaultConfig::parse(text);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(FaultConfig, ParsesAllKeys) {
  const FaultConfig config = FaultConfig::parse("delay=50,jitter=10,drop=0.2,seed=7");
  EXPECT_DOUBLE_EQ(config.delay_ms, 50.0);
  EXPECT_DOUBLE_EQ(config.jitter_ms, 10.0);
  EXPECT_DOUBLE_EQ(config.drop, 0.2);
  EXPECT_EQ(config.seed, 7u);
  EXPECT_TRUE(config.enabled());
}

TEST(FaultConfig, EmptyTextIsDisabled) {
  for (const std::string text : {"", "   "}) {
    const FaultConfig config = FaultConfig::parse(text);
    EXPECT_FALSE(config.enabled()) << "'" << text << "'";
    EXPECT_EQ(config.delay_ms, 0.0);
    EXPECT_EQ(config.jitter_ms, 0.0);
    EXPECT_EQ(config.drop, 0.0);
    EXPECT_EQ(config.seed, FaultConfig{}.seed);
  }
}

TEST(FaultConfig, MissingKeysKeepDefaultsAnyOrderAndSpaces) {
  const FaultConfig config = FaultConfig::parse(" seed = 42 , drop=0.5 ");
  EXPECT_EQ(config.delay_ms, 0.0);
  EXPECT_EQ(config.jitter_ms, 0.0);
  EXPECT_DOUBLE_EQ(config.drop, 0.5);
  EXPECT_EQ(config.seed, 42u);
  EXPECT_TRUE(config.enabled());
  EXPECT_TRUE(FaultConfig::parse("jitter=5").enabled());
  EXPECT_TRUE(FaultConfig::parse("delay=0.5").enabled());
  EXPECT_FALSE(FaultConfig::parse("delay=0,jitter=0,drop=0,seed=3").enabled());
}

TEST(FaultConfig, AcceptsBoundaryValues) {
  EXPECT_DOUBLE_EQ(FaultConfig::parse("drop=1").drop, 1.0);
  EXPECT_DOUBLE_EQ(FaultConfig::parse("drop=0").drop, 0.0);
  EXPECT_DOUBLE_EQ(FaultConfig::parse("delay=1e3").delay_ms, 1000.0);
  EXPECT_EQ(FaultConfig::parse("seed=18446744073709551615").seed, UINT64_MAX);
}

TEST(FaultConfig, ToStringPrintsTheParseFormat) {
  EXPECT_EQ(FaultConfig::parse("delay=50,jitter=10,drop=0.2,seed=7").to_string(), "delay=50,jitter=10,drop=0.2,seed=7");
  EXPECT_EQ(FaultConfig{}.to_string(), "delay=0,jitter=0,drop=0,seed=1");
}

TEST(FaultConfig, ToStringRoundTrips) {
  FaultConfig config;
  config.delay_ms = 12.345;
  config.jitter_ms = 0.1;
  config.drop = 1.0 / 3.0;
  config.seed = 9876543210123ULL;
  const FaultConfig back = FaultConfig::parse(config.to_string());
  EXPECT_EQ(back.delay_ms, config.delay_ms);
  EXPECT_EQ(back.jitter_ms, config.jitter_ms);
  EXPECT_EQ(back.drop, config.drop);
  EXPECT_EQ(back.seed, config.seed);
}

TEST(FaultConfig, RejectsBadItemsNamingThem) {
  struct Case {
    const char* text;
    const char* item;  // must appear in the message
  };
  const Case cases[] = {
      {"delay=50,speed=3", "speed=3"},    // unknown key
      {"delay=-1", "delay=-1"},           // negative delay
      {"jitter=-0.5", "jitter=-0.5"},     // negative jitter
      {"delay=inf", "delay=inf"},         // not finite
      {"jitter=nan", "jitter=nan"},       // not finite
      {"drop=1.5", "drop=1.5"},           // not a probability
      {"drop=-0.1", "drop=-0.1"},         // not a probability
      {"drop=abc", "drop=abc"},           // not a number
      {"delay=50ms", "delay=50ms"},       // trailing garbage
      {"delay=", "delay="},               // no value
      {"seed=1.5", "seed=1.5"},           // not an integer
      {"seed=-3", "seed=-3"},             // negative
      {"seed=18446744073709551616", "seed=18446744073709551616"},  // overflows 64 bits
      {"delay", "delay"},                 // no '='
      {"delay=1,delay=2", "delay=2"},     // duplicate
      {"delay=1,,drop=0.1", "empty item"},  // empty item
      {"delay=1,", "empty item"},         // trailing comma
      {"burst=200", "burst=200"},         // no fraction
      {"burst=200@1", "burst=200@1"},     // fraction not below 1
      {"burst=-5@0.1", "burst=-5@0.1"},   // negative length
      {"delay=20000", "delay=20000"},     // over 10 s (core/link_faults' bound, shared by both layers)
      {"drop=0.1,vehicles=2", "vehicles="},  // per-vehicle selection is the simulated layer's
  };
  for (const Case& c : cases) {
    const std::string message = parse_error(c.text);
    EXPECT_NE(message, "") << c.text << " was accepted";
    EXPECT_NE(message.find(c.item), std::string::npos) << c.text << ": message '" << message << "'";
  }
}

// Gilbert-Elliott bursts on the wire (the same process as core/link_faults in simulated time).
TEST(FaultConfig, BurstsParseEnableAndRoundTrip) {
  const auto config = FaultConfig::parse("burst=200@0.05,seed=3");
  EXPECT_TRUE(config.enabled());
  EXPECT_EQ(config.burst_ms, 200.0);
  EXPECT_EQ(config.burst_fraction, 0.05);
  EXPECT_EQ(config.to_string(), "delay=0,jitter=0,drop=0,burst=200@0.05,seed=3");
  EXPECT_EQ(FaultConfig::parse(config.to_string()).to_string(), config.to_string());
  EXPECT_FALSE(FaultConfig::parse("burst=200@0").enabled());
  EXPECT_EQ(FaultConfig::parse("delay=5").to_string(), "delay=5,jitter=0,drop=0,seed=1");  // unchanged without bursts
}

// One parser for both fault layers. The wire layer's text means
// what sim_world's --state-faults means (core/link_faults), and a spec one
// accepts the other accepts too (vehicles= aside).
TEST(FaultConfig, ParsesAsTheSimulatedLayerDoes) {
  for (const std::string text : {"", "delay=50,jitter=10,drop=0.2,seed=7", " seed = 42 , drop=0.5 ", "burst=200@0.05,seed=3",
                                 "delay=1e3", "seed=18446744073709551615", "delay=12.345,jitter=0.1"}) {
    EXPECT_EQ(FaultConfig::parse(text).to_string(), LinkFaultSpec::parse(text).to_string()) << text;
    EXPECT_EQ(FaultConfig::parse(text).spec().to_string(), LinkFaultSpec::parse(text).to_string()) << text;
  }
}

TEST(UserTrafficPort, ClassifiesTheWellKnownPorts) {
  for (std::uint32_t domain : {0u, 1u, 42u, 201u, 232u}) {
    EXPECT_FALSE(is_user_traffic_port(metatraffic_multicast(domain))) << "domain " << domain;
    EXPECT_TRUE(is_user_traffic_port(user_multicast(domain))) << "domain " << domain;
    for (std::uint32_t id : {0u, 1u, 2u, 50u, 119u}) {
      if (metatraffic_unicast(domain, id) > 65535) continue;
      EXPECT_FALSE(is_user_traffic_port(metatraffic_unicast(domain, id))) << "domain " << domain << " id " << id;
      EXPECT_TRUE(is_user_traffic_port(user_unicast(domain, id))) << "domain " << domain << " id " << id;
    }
  }
}

TEST(UserTrafficPort, ConcreteValues) {
  EXPECT_FALSE(is_user_traffic_port(7400));   // domain 0 metatraffic multicast
  EXPECT_TRUE(is_user_traffic_port(7401));    // domain 0 user multicast
  EXPECT_FALSE(is_user_traffic_port(7410));   // domain 0, participant 0 metatraffic unicast
  EXPECT_TRUE(is_user_traffic_port(7411));    // domain 0, participant 0 user unicast
  EXPECT_FALSE(is_user_traffic_port(57660));  // domain 201, participant 0 metatraffic unicast
  EXPECT_TRUE(is_user_traffic_port(57663));   // domain 201, participant 1 user unicast
}

TEST(UserTrafficPort, ParticipantIdsPastTheDomainGainKeepTheirClass) {
  // id 120: offsets 250 and 251 spill into the next domain's range; parity
  // still tells them apart.
  EXPECT_FALSE(is_user_traffic_port(metatraffic_unicast(0, 120)));
  EXPECT_TRUE(is_user_traffic_port(user_unicast(0, 120)));
  EXPECT_FALSE(is_user_traffic_port(metatraffic_unicast(3, 200)));
  EXPECT_TRUE(is_user_traffic_port(user_unicast(3, 200)));
}

TEST(UserTrafficPort, PortsBelowTheBaseAreNotUserData) {
  EXPECT_FALSE(is_user_traffic_port(0));
  EXPECT_FALSE(is_user_traffic_port(7399));
  EXPECT_FALSE(is_user_traffic_port(7397));
  EXPECT_FALSE(is_user_traffic_port(53));
}

TEST(FaultStats, SnapshotCopiesTheCounters) {
  FaultStats stats;
  stats.datagrams_seen = 10;
  stats.datagrams_dropped = 3;
  stats.datagrams_delayed = 7;
  const FaultStats copy = stats.snapshot();
  EXPECT_EQ(copy.datagrams_seen, 10u);
  EXPECT_EQ(copy.datagrams_dropped, 3u);
  EXPECT_EQ(copy.datagrams_delayed, 7u);
}

TEST(MakeFaultTransport, RejectsANullLowLevelDescriptor) {
  EXPECT_THROW(make_fault_transport(FaultConfig{}, nullptr), std::invalid_argument);
}

TEST(MakeFaultTransport, ReturnsADescriptorSizedLikeTheUdpOneItWraps) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  auto descriptor = make_fault_transport(FaultConfig::parse("drop=0.1"), udp);
  ASSERT_NE(descriptor, nullptr);
  EXPECT_EQ(descriptor->max_message_size(), udp->max_message_size());
  EXPECT_EQ(descriptor->min_send_buffer_size(), udp->min_send_buffer_size());
}

}  // namespace
}  // namespace swarm::dds
