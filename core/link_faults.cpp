#include "core/link_faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "core/constants.hpp"

namespace swarm {
namespace {

// An arrival exactly on a tick boundary counts as just after it (see the header).
constexpr double kBoundary = 1e-9;
// Longest delay + jitter accepted: 10 s of simulated time.
constexpr double kMaxDelayMs = 10000.0;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t stream_seed(std::uint64_t seed, LinkDirection direction, VehicleId vehicle, std::uint64_t purpose) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(direction));
  h = splitmix64(h ^ vehicle);
  return splitmix64(h ^ purpose);
}

// Uniform in [0, 1) from 53 random bits: the same numbers on every standard
// library, unlike std::uniform_real_distribution.
double unit_draw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double exponential_draw(std::mt19937_64& rng, double mean) { return -mean * std::log1p(-unit_draw(rng)); }

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\n\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\n\r");
  return text.substr(first, last - first + 1);
}

[[noreturn]] void bad_item(std::string_view item, const std::string& why) {
  throw std::invalid_argument("fault spec item '" + std::string(item) + "': " + why);
}

double parse_number(std::string_view item, std::string_view value) {
  double number = 0.0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), number);
  if (value.empty() || error != std::errc() || end != value.data() + value.size())
    bad_item(item, "'" + std::string(value) + "' is not a number");
  if (!std::isfinite(number)) bad_item(item, "value must be finite");
  return number;
}

std::uint64_t parse_whole(std::string_view item, std::string_view value) {
  std::uint64_t number = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), number);
  if (value.empty() || error != std::errc() || end != value.data() + value.size())
    bad_item(item, "'" + std::string(value) + "' is not a whole number");
  return number;
}

void parse_ids(std::string_view item, std::string_view text, std::vector<VehicleId>& ids) {
  const auto dash = text.find('-');
  const auto id = [&](std::string_view s) {
    const std::uint64_t v = parse_whole(item, s);
    if (v < 1 || v > 1000000) bad_item(item, "vehicle id " + std::string(s) + " is not in 1..1000000");
    return static_cast<VehicleId>(v);
  };
  if (dash == std::string_view::npos) {
    ids.push_back(id(text));
    return;
  }
  const VehicleId lo = id(text.substr(0, dash)), hi = id(text.substr(dash + 1));
  if (hi < lo) bad_item(item, "empty id range");
  for (VehicleId v = lo; v <= hi; ++v) ids.push_back(v);
}

std::string format_number(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (error != std::errc()) return std::to_string(value);
  return std::string(buffer, end);
}

}  // namespace

bool LinkFaultSpec::applies_to(VehicleId id) const {
  return vehicles.empty() || std::binary_search(vehicles.begin(), vehicles.end(), id);
}

bool LinkFaultSpec::applies_to_link(VehicleId receiver, VehicleId sender) const {
  return applies_to(receiver) && (senders.empty() || std::binary_search(senders.begin(), senders.end(), sender));
}

LinkFaultSpec LinkFaultSpec::parse(const std::string& text) {
  LinkFaultSpec spec;
  const std::string_view all = trim(text);
  std::vector<VehicleId>* in_ids = nullptr;  // the list bare ids after vehicles= or from= go to
  std::set<std::string_view> seen;  // each key once: "delay=1,delay=2" is a typo, not a choice
  std::size_t start = 0;
  while (start <= all.size() && !all.empty()) {
    const std::size_t comma = all.find(',', start);
    const std::string_view item = trim(all.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    start = comma == std::string_view::npos ? all.size() + 1 : comma + 1;
    if (item.empty()) bad_item(item, "empty item (two commas in a row?)");
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) {
      if (!in_ids) bad_item(item, "expected key=value (keys: delay, jitter, drop, burst, seed, vehicles, from)");
      parse_ids(item, item, *in_ids);
      continue;
    }
    in_ids = nullptr;
    const std::string_view key = trim(item.substr(0, eq));
    const std::string_view value = trim(item.substr(eq + 1));
    if (!seen.insert(key).second) bad_item(item, "'" + std::string(key) + "' given twice");
    if (key == "delay" || key == "jitter") {
      const double ms = parse_number(item, value);
      if (ms < 0.0 || ms > kMaxDelayMs) bad_item(item, "must be in [0, 10000] ms");
      (key == "delay" ? spec.delay_ms : spec.jitter_ms) = ms;
    } else if (key == "drop") {
      const double p = parse_number(item, value);
      if (p < 0.0 || p > 1.0) bad_item(item, "must be a probability in [0, 1]");
      spec.drop = p;
    } else if (key == "burst") {
      const auto at = value.find('@');
      if (at == std::string_view::npos) bad_item(item, "expected burst=LEN_MS@FRACTION, e.g. burst=200@0.05");
      const double ms = parse_number(item, trim(value.substr(0, at)));
      const double fraction = parse_number(item, trim(value.substr(at + 1)));
      if (ms < 0.0 || ms > 1e6) bad_item(item, "mean burst length must be in [0, 1e6] ms");
      if (fraction < 0.0 || fraction >= 1.0) bad_item(item, "fraction of time in bursts must be in [0, 1)");
      spec.burst_ms = ms;
      spec.burst_fraction = fraction;
    } else if (key == "seed") {
      spec.seed = parse_whole(item, value);
    } else if (key == "vehicles" || key == "from") {
      in_ids = key == "vehicles" ? &spec.vehicles : &spec.senders;
      parse_ids(item, value, *in_ids);
    } else {
      bad_item(item, "unknown key '" + std::string(key) + "' (keys: delay, jitter, drop, burst, seed, vehicles, from)");
    }
  }
  if (spec.delay_ms + spec.jitter_ms > kMaxDelayMs) bad_item(all, "delay + jitter must be at most 10000 ms");
  for (std::vector<VehicleId>* ids : {&spec.vehicles, &spec.senders}) {
    std::sort(ids->begin(), ids->end());
    ids->erase(std::unique(ids->begin(), ids->end()), ids->end());
  }
  return spec;
}

std::string LinkFaultSpec::to_string() const {
  std::string s = "delay=" + format_number(delay_ms) + ",jitter=" + format_number(jitter_ms) +
                  ",drop=" + format_number(drop);
  if (burst_ms > 0.0 && burst_fraction > 0.0)
    s += ",burst=" + format_number(burst_ms) + "@" + format_number(burst_fraction);
  s += ",seed=" + std::to_string(seed);
  if (!vehicles.empty()) {
    s += ",vehicles=";
    for (std::size_t i = 0; i < vehicles.size(); ++i) s += (i ? "," : "") + std::to_string(vehicles[i]);
  }
  if (!senders.empty()) {
    s += ",from=";
    for (std::size_t i = 0; i < senders.size(); ++i) s += (i ? "," : "") + std::to_string(senders[i]);
  }
  return s;
}

// ---- LinkFaultProcess ----

LinkFaultProcess::LinkFaultProcess(const LinkFaultSpec& spec, LinkDirection direction, VehicleId vehicle)
    : spec_(spec),
      faulted_(spec.enabled() && spec.applies_to(vehicle)),
      rng_(stream_seed(spec.seed, direction, vehicle, 1)),
      burst_rng_(stream_seed(spec.seed, direction, vehicle, 2)) {
  if (spec_.burst_ms > 0.0 && spec_.burst_fraction > 0.0) {
    // Good periods of mean burst_ms (1 - f) / f give the fraction f in bursts.
    next_switch_s_ = exponential_draw(burst_rng_, 1e-3 * spec_.burst_ms * (1.0 - spec_.burst_fraction) / spec_.burst_fraction);
  }
}

bool LinkFaultProcess::in_burst(double t_s) {
  if (!(faulted_ && spec_.burst_ms > 0.0 && spec_.burst_fraction > 0.0)) return false;
  const double bad_mean_s = 1e-3 * spec_.burst_ms;
  const double good_mean_s = bad_mean_s * (1.0 - spec_.burst_fraction) / spec_.burst_fraction;
  while (next_switch_s_ <= t_s) {
    bad_ = !bad_;
    next_switch_s_ += exponential_draw(burst_rng_, bad_ ? bad_mean_s : good_mean_s);
  }
  return bad_;
}

LinkFaultProcess::Fate LinkFaultProcess::send(double t_s) {
  if (!faulted_) return {};
  const double drop_draw = unit_draw(rng_);
  const double jitter_draw = unit_draw(rng_);
  Fate fate;
  fate.lost = drop_draw < spec_.drop || in_burst(t_s);
  fate.delay_ms = spec_.delay_ms + spec_.jitter_ms * jitter_draw;
  return fate;
}

// ---- PerLinkFaults ----

namespace {

// Stream purposes of a per-link hash.
constexpr std::uint64_t kDropDraw = 1, kJitterDraw = 3, kSojourn = 2;

double unit_from(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

std::uint64_t link_hash(std::uint64_t seed, LinkDirection direction, VehicleId receiver, VehicleId sender) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(direction));
  h = splitmix64(h ^ receiver);
  return splitmix64(h ^ sender);
}

// The draw of `purpose` number `counter` on a link: uniform in [0, 1).
double link_draw(std::uint64_t link, std::uint64_t purpose, std::uint64_t counter) {
  return unit_from(splitmix64(splitmix64(link ^ purpose) ^ counter));
}

}  // namespace

PerLinkFaults::PerLinkFaults(const LinkFaultSpec& spec, LinkDirection direction, double period_s, std::uint64_t memory_ticks)
    : spec_(spec),
      direction_(direction),
      period_s_(period_s),
      memory_ticks_(memory_ticks),
      enabled_(spec.enabled()),
      bursts_(spec.burst_ms > 0.0 && spec.burst_fraction > 0.0) {}

std::uint64_t PerLinkFaults::arrival_tick(double arrival) {
  return static_cast<std::uint64_t>(std::floor(arrival + kBoundary));
}

PerLinkFaults::Burst& PerLinkFaults::link(VehicleId receiver, VehicleId sender, std::uint64_t tick) {
  if (tick > latest_tick_) {
    // Forget the links not asked about within the memory, every memory's worth
    // of ticks: asked again, one is regenerated from time 0, the same.
    if (tick / std::max<std::uint64_t>(memory_ticks_, 1) != latest_tick_ / std::max<std::uint64_t>(memory_ticks_, 1)) {
      for (auto it = links_.begin(); it != links_.end();)
        it = it->second.last_tick + memory_ticks_ < tick ? links_.erase(it) : std::next(it);
    }
    latest_tick_ = tick;
  }
  auto [it, inserted] = links_.try_emplace({receiver, sender});
  Burst& burst = it->second;
  if (inserted) {
    burst.link_hash = link_hash(spec_.seed, direction_, receiver, sender);
    if (bursts_) {
      // Good periods of mean burst_ms (1 - f) / f give the fraction f in bursts.
      const double good_mean_s = 1e-3 * spec_.burst_ms * (1.0 - spec_.burst_fraction) / spec_.burst_fraction;
      burst.next_switch_s = -good_mean_s * std::log1p(-link_draw(burst.link_hash, kSojourn, burst.next_sojourn++));
    }
  }
  burst.last_tick = std::max(burst.last_tick, tick);
  return burst;
}

bool PerLinkFaults::in_burst(Burst& burst, double t_s, double forget_before_s) {
  const double bad_mean_s = 1e-3 * spec_.burst_ms;
  const double good_mean_s = bad_mean_s * (1.0 - spec_.burst_fraction) / spec_.burst_fraction;
  while (burst.next_switch_s <= t_s) {
    burst.switches.push_back(burst.next_switch_s);
    burst.bad_after = !burst.bad_after;
    const double mean = burst.bad_after ? bad_mean_s : good_mean_s;
    burst.next_switch_s += -mean * std::log1p(-link_draw(burst.link_hash, kSojourn, burst.next_sojourn++));
  }
  while (!burst.switches.empty() && burst.switches.front() < forget_before_s) {
    burst.switches.pop_front();
    burst.bad_before = !burst.bad_before;
  }
  // The state at t_s: flipped once by every switch at or before it.
  const auto flips = std::upper_bound(burst.switches.begin(), burst.switches.end(), t_s) - burst.switches.begin();
  return burst.bad_before != (flips % 2 == 1);
}

PerLinkFaults::Fate PerLinkFaults::fate(VehicleId receiver, VehicleId sender, std::uint64_t tick) {
  Fate fate;
  fate.arrival = static_cast<double>(tick);
  if (!faulted(receiver, sender)) return fate;
  Burst& burst = link(receiver, sender, tick);
  const double t_s = static_cast<double>(tick) * period_s_;
  const std::uint64_t oldest = burst.last_tick > memory_ticks_ ? burst.last_tick - memory_ticks_ : 0;
  fate.lost = link_draw(burst.link_hash, kDropDraw, tick) < spec_.drop ||
              (bursts_ && in_burst(burst, t_s, static_cast<double>(oldest) * period_s_));
  const double delay_ms = spec_.delay_ms + spec_.jitter_ms * link_draw(burst.link_hash, kJitterDraw, tick);
  fate.arrival += 1e-3 * delay_ms / period_s_;
  return fate;
}

// ---- StateLink ----

StateLink::StateLink(const LinkFaultSpec& spec, VehicleId vehicle, double period_s)
    : process_(spec, LinkDirection::kState, vehicle), period_s_(period_s) {}

StateView StateLink::publish(std::uint64_t k) {
  const LinkFaultProcess::Fate fate = process_.send(static_cast<double>(k) * period_s_);
  if (fate.lost) {
    ++lost_;
  } else {
    in_flight_.push_back({k, static_cast<double>(k) + 1e-3 * fate.delay_ms / period_s_});
  }
  held_.fresh = false;
  double best_arrival = 0.0;
  std::optional<std::uint64_t> best;
  for (const InFlight& f : in_flight_) {
    if (std::floor(f.arrival + kBoundary) > static_cast<double>(k)) continue;  // still in flight
    if (!best || f.tick > *best) {
      best = f.tick;
      best_arrival = f.arrival;
    }
  }
  if (best && (!held_.has_state || *best > held_.tick)) {
    held_.has_state = true;
    held_.tick = *best;
    held_.fresh = true;
    held_.phase = std::clamp(best_arrival - static_cast<double>(k), 0.0, std::nextafter(1.0, 0.0));
  }
  // Arrived ones are consumed; anything not newer than the held state is useless.
  in_flight_.erase(std::remove_if(in_flight_.begin(), in_flight_.end(),
                                  [&](const InFlight& f) {
                                    return std::floor(f.arrival + kBoundary) <= static_cast<double>(k) ||
                                           (held_.has_state && f.tick <= held_.tick);
                                  }),
                   in_flight_.end());
  return held_;
}

// ---- CommandLink ----

CommandLink::CommandLink(const LinkFaultSpec& spec, VehicleId vehicle, double period_s)
    : process_(spec, LinkDirection::kCommand, vehicle), period_s_(period_s) {}

void CommandLink::send(std::uint64_t k, double phase, const QuadInput& command) {
  const double sent = static_cast<double>(k) + phase;
  const LinkFaultProcess::Fate fate = process_.send(sent * period_s_);
  if (fate.lost) {
    ++lost_;
    return;
  }
  const double arrival = sent + 1e-3 * fate.delay_ms / period_s_;
  const auto effect = std::max(k, static_cast<std::uint64_t>(std::floor(arrival + kBoundary)));
  in_flight_.push_back({k, effect, command});
}

std::optional<QuadInput> CommandLink::due(std::uint64_t m) {
  const InFlight* best = nullptr;
  for (const InFlight& f : in_flight_)
    if (f.effect_tick <= m && (!best || f.answered_tick > best->answered_tick)) best = &f;
  std::optional<QuadInput> out;
  if (best && (!applied_any_ || best->answered_tick > applied_tick_)) {
    out = best->command;
    applied_any_ = true;
    applied_tick_ = best->answered_tick;
  }
  in_flight_.erase(std::remove_if(in_flight_.begin(), in_flight_.end(),
                                  [&](const InFlight& f) {
                                    return f.effect_tick <= m || (applied_any_ && f.answered_tick <= applied_tick_);
                                  }),
                   in_flight_.end());
  return out;
}

// ---- agent input ----

AgentInput classify_agent_input(const StateView& view, std::uint64_t k, double period_s, double input_timeout_s) {
  if (!view.has_state) return AgentInput::kNone;
  if (view.fresh) return AgentInput::kFresh;
  const double age_s = static_cast<double>(k - view.tick) * period_s;
  // The same slack as the world's command timeout, so 0.5 s at 100 Hz does not flip on rounding.
  return age_s <= input_timeout_s + kTimeEpsilon_s ? AgentInput::kStale : AgentInput::kTimedOut;
}

// ---- SimulatedTimeFaults ----

SimulatedTimeFaults::SimulatedTimeFaults(const LinkFaultSpec& states, const LinkFaultSpec& commands,
                                         const std::vector<VehicleId>& vehicles, double period_s)
    : enabled_(states.enabled() || commands.enabled()) {
  for (VehicleId id : vehicles) {
    state_links_.emplace(id, StateLink(states, id, period_s));
    command_links_.emplace(id, CommandLink(commands, id, period_s));
  }
}

StateView SimulatedTimeFaults::publish_state(VehicleId id, std::uint64_t k) {
  auto it = state_links_.find(id);
  if (it == state_links_.end()) return {true, k, true, 0.0};
  return it->second.publish(k);
}

void SimulatedTimeFaults::send_command(VehicleId id, std::uint64_t k, double phase, const QuadInput& command) {
  auto it = command_links_.find(id);
  if (it == command_links_.end()) return;
  ++counters_.commands_sent;
  it->second.send(k, phase, command);
}

std::optional<QuadInput> SimulatedTimeFaults::command_due(VehicleId id, std::uint64_t m) {
  auto it = command_links_.find(id);
  if (it == command_links_.end()) return std::nullopt;
  auto c = it->second.due(m);
  if (c) ++counters_.commands_applied;
  return c;
}

LinkFaultCounters SimulatedTimeFaults::counters() const {
  LinkFaultCounters c = counters_;
  for (const auto& [id, link] : state_links_) c.states_lost += link.lost();
  for (const auto& [id, link] : command_links_) c.commands_lost += link.lost();
  return c;
}

}  // namespace swarm
