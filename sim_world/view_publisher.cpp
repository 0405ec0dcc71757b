#include "sim_world/view_publisher.hpp"

#include <algorithm>

#include "dds/translators.hpp"
#include "swarm_msgs/topics.hpp"

namespace swarm {

ViewPublisher::ViewPublisher(dds::Participant& participant, const Scenario& scenario, const LinkFaultSpec& network)
    : scenario_(scenario),
      law_(make_law(scenario.controller)),
      builder_(*law_, scenario.controller, network, scenario.world.tick_period(), scenario.agent.input_timeout_s) {
  std::vector<VehicleId> ids = scenario.vehicle_ids();
  std::sort(ids.begin(), ids.end());
  channels_.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    channels_[i].id = ids[i];
    channels_[i].writer = std::make_unique<dds::Writer<msg::VehicleView, msg::VehicleViewPubSubType>>(
        participant, msg::vehicle_view_topic(ids[i]), msg::kQosVehicleWriter);
  }
}

void ViewPublisher::publish(const msg::SwarmState& header, const std::vector<VehicleSnapshot>& states,
                            const Mission& mission) {
  if (mission.revisions.formation != formation_revision_) {
    for (Channel& c : channels_)
      c.formation = local_formation(mission.formation, c.id, scenario_.controller.gain_normalisation,
                                    scenario_.controller.bending);
    formation_revision_ = mission.revisions.formation;
  }
  builder_.add_tick(header.tick(), states);
  neighbour_entries_ = 0;
  for (Channel& c : channels_) {
    builder_.view_for(c.id, c.formation, view_);
    msg::VehicleView& m = c.sample;
    dds::to_msg(view_, m);
    m.tick(header.tick());
    m.sim_time(header.sim_time());
    m.lockstep(header.lockstep());
    m.world_epoch(header.world_epoch());
    m.formation_revision(header.formation_revision());
    m.goal_revision(header.goal_revision());
    m.obstacles_revision(header.obstacles_revision());
    m.real_time_factor(header.real_time_factor());
    m.late_ticks(header.late_ticks());
    m.slow_windows(header.slow_windows());
    m.wall_stamp_ns(dds::wall_clock_ns());
    c.writer->write(m);
    neighbour_entries_ += view_.neighbours.size();
  }
}

void ViewPublisher::resend(const std::vector<VehicleId>& ids) {
  for (Channel& c : channels_) {
    if (!std::binary_search(ids.begin(), ids.end(), c.id)) continue;
    c.sample.wall_stamp_ns(dds::wall_clock_ns());
    c.writer->write(c.sample);
  }
}

std::vector<VehicleId> ViewPublisher::without_reader() const {
  std::vector<VehicleId> ids;
  for (const Channel& c : channels_)
    if (c.writer->matched() == 0) ids.push_back(c.id);
  return ids;
}

}  // namespace swarm
