#include "sim_world/command_inbox.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

CommandInbox::CommandInbox(const std::vector<VehicleId>& vehicles) {
  for (const VehicleId id : vehicles) slots_[id] = Slot{};
  for (const auto& [id, slot] : slots_) vehicles_.push_back(id);  // sorted, once each
}

CommandInbox::Admission CommandInbox::admit(const ReceivedCommand& c, const CommandSender& sender) {
  const auto it = slots_.find(c.vehicle);
  if (it == slots_.end()) return Admission::kNotOurs;
  if (std::find(sender.vehicles.begin(), sender.vehicles.end(), c.vehicle) == sender.vehicles.end()) {
    if (!sender.resolved) {
      ++unverified_;
      return Admission::kUnverified;
    }
    ++foreign_;
    return Admission::kForeign;
  }
  Slot& slot = it->second;
  // A NaN or infinite input would make the vehicle's state non-finite for
  // good (and every neighbour's command with it): refuse it like a lost
  // sample, so a broken or hostile agent ends in failsafe, not in NaN.
  const QuadInput& u = c.input;
  if (!(std::isfinite(u.thrust) && std::isfinite(u.tau_theta) && std::isfinite(u.tau_phi) &&
        std::isfinite(u.tau_psi))) {
    ++slot.refused;
    return Admission::kNonFinite;
  }
  // Newest answer wins; a late duplicate of an older tick is ignored.
  if (slot.has_command && c.state_tick < slot.latest.state_tick) return Admission::kOlder;
  slot.latest = c;
  slot.has_command = true;
  ++slot.received;
  return Admission::kAccepted;
}

bool CommandInbox::answers(VehicleId id, std::uint64_t tick) const {
  const auto it = slots_.find(id);
  return it != slots_.end() && it->second.has_command && it->second.latest.state_tick == tick;
}

std::optional<ReceivedCommand> CommandInbox::take_answer(VehicleId id, std::uint64_t tick) {
  Slot& slot = slots_.at(id);
  if (!answers(id, tick) || !new_since_taken(slot)) return std::nullopt;
  slot.taken_sequence = slot.latest.sequence;
  slot.taken_any = true;
  return slot.latest;
}

std::optional<ReceivedCommand> CommandInbox::take_newest(VehicleId id) {
  Slot& slot = slots_.at(id);
  if (!slot.has_command || !new_since_taken(slot) || slot.latest.not_commanding) return std::nullopt;
  slot.taken_sequence = slot.latest.sequence;
  slot.taken_any = true;
  return slot.latest;
}

}  // namespace swarm
