#pragma once
// sim_world's per-vehicle views: every tick, each vehicle's agent gets a
// VehicleView on its own topic (swarm/vehicle_<id>/view, idl/swarm.idl) with
// its own state (onboard) and the neighbours its law needs, built by the core
// ViewBuilder (core/agent_views.hpp) that the in-process runner uses too, so a
// lockstep run stays bit-identical to it. In lockstep, --state-faults are the
// builder's network faults: they act per link j -> i on neighbour entries only.
#include <cstdint>
#include <memory>
#include <vector>

#include "core/agent_views.hpp"
#include "core/control_law.hpp"
#include "core/mission.hpp"
#include "core/scenario.hpp"
#include "dds/participant.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"

namespace swarm {

class ViewPublisher {
 public:
  // `network`: the link faults on neighbour entries (disabled: every neighbour at the view's tick).
  ViewPublisher(dds::Participant& participant, const Scenario& scenario, const LinkFaultSpec& network);
  // Tick `header.tick()`'s views from `states` (every vehicle, ascending id)
  // and the mission in force; the header's tick, times, revisions and pace go
  // into every view, with its own wall stamp. Published at once.
  void publish(const msg::SwarmState& header, const std::vector<VehicleSnapshot>& states, const Mission& mission);
  // Lockstep: this tick's views again, for the vehicles in `ids` (lost samples).
  void resend(const std::vector<VehicleId>& ids);
  // Vehicles whose view no agent reads yet.
  std::vector<VehicleId> without_reader() const;
  // The last views' neighbour entries, summed (the figure behind bytes per agent per tick).
  std::uint64_t neighbour_entries() const { return neighbour_entries_; }
  // Network faults over the run: needed neighbours whose sample of the view's
  // tick was lost on their link, and needed neighbours left out as stale.
  std::uint64_t states_lost() const { return builder_.states_lost(); }
  std::uint64_t neighbours_stale() const { return builder_.neighbours_stale(); }

 private:
  struct Channel {
    VehicleId id = 0;
    std::unique_ptr<dds::Writer<msg::VehicleView, msg::VehicleViewPubSubType>> writer;
    msg::VehicleView sample;  // the tick's view, reused
    LocalFormation formation;
  };
  const Scenario& scenario_;
  std::unique_ptr<const ControlLaw> law_;
  ViewBuilder builder_;
  std::vector<Channel> channels_;  // ascending id
  std::uint64_t formation_revision_ = 0;  // of the channels' local formations (0: none yet)
  VehicleView view_;  // scratch
  std::uint64_t neighbour_entries_ = 0;
};

}  // namespace swarm
