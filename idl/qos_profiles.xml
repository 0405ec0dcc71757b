<?xml version="1.0" encoding="UTF-8"?>
<!--
  QoS profiles for every DataWriter and DataReader that crosses a process
  boundary. Names are the kQos* constants of idl/swarm.idl. Participants
  (transports, discovery) are configured in dds/participant.cpp because they
  depend on the command line (transport choice, fault injection, peers).

  Streams (swarm/state, swarm/vehicle_<id>/view and /command,
  swarm/command_batch, swarm/agent_status):
    best-effort, keep-last, volatile. A control loop wants the newest sample;
    a retransmitted old state is worse than none. The recorder, which wants
    every tick, reads swarm/state_batch instead (swarm_batch_*: reliable). Liveliness AUTOMATIC with a
    1 s lease lets the simulator notice an agent process that died (kill -9)
    even in lockstep, where silence may also mean "still computing".
  Mission (goal, obstacles, formation):
    reliable, transient-local, keep-last 1: a late-joining agent or ground
    station gets the current mission at once; only the newest revision matters.
  Events (collisions, failsafe): reliable, transient-local, keep-last 256
    (the newest 256 events per writer) so a recorder that joins a little late
    still sees them.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="swarm_stream_writer">
      <!-- Depth 64: a best-effort writer's history; no process uses data
           sharing (dds/participant.cpp says why), so readers get samples from
           their sockets. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>

    <data_writer profile_name="swarm_batch_writer">
      <!-- swarm/state_batch, the recorder's copy of the states
           (kStateBatchTicks ticks per sample). Reliable: a lost datagram is
           repaired. Depth 64 batches = 1024 ticks, far more than a lockstep
           recorder may lag (kRecorderWindowTicks, idl/swarm.idl), so no batch a
           live recorder still needs leaves the history; keep-last, so a
           realtime simulator never blocks on a slow reader. Transient-local,
           for a reader that asks for it: a Cyclone DDS volatile reader whose
           side of the match completes after the first batches went out starts
           at the writer's newest batch (seen beside a CPU hog: the Cyclone
           recorder missed ticks 0-127, the window let the simulator run on
           before it had acknowledged anything); transient-local, it gets them
           from this history. allocated_samples:
           payloads reserved up front at the type's maximum size (16 states of
           256 vehicles, ~0.5 MB each); the pool grows on demand. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><allocated_samples>2</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- A reader learns of a lost sample from the next heartbeat, and
           heartbeats go out only while a reader has not acknowledged: 25 ms
           bounds a repair's delay (Fast DDS' default is 3 s). -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>25000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="swarm_stream_reader">
      <!-- allocated_samples: payloads reserved up front, each of the type's
           maximum size (SwarmState 33 KB, Formation 131 KB). Fast DDS' default
           of 100 per reader was 3.3 MB for the state reader alone, most of an
           agent's heap (heaptrack, docs/performance.md "Memory"); the pool
           still grows on demand up to max_samples, so nothing is dropped. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos><allocated_samples>4</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_reader profile_name="swarm_record_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- The per-vehicle topics (swarm/vehicle_<id>/view and /command) and
         swarm/command_batch: the stream QoS (best-effort, volatile, liveliness
         AUTOMATIC 1 s), keep-last 1: each side wants the newest sample only.
         DYNAMIC_REUSABLE: payloads are allocated at a sample's own size and
         reused, not reserved at the type's bound (a VehicleView of
         kVehiclesMax neighbours is ~0.5 MB, and sim_world holds one writer per
         vehicle). -->
    <data_writer profile_name="swarm_vehicle_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="swarm_vehicle_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <data_reader profile_name="swarm_batch_reader">
      <!-- A recorder's swarm/state_batch: reliable and keep-all, so every
           batch arrives, in order; a full history (the recorder's DDS thread
           moves samples out at once) refuses a sample, which the writer resends.
           Volatile: a recorder records from the moment it joined, not the
           writer's last 1024 ticks before it (a second recorder started
           while the swarm flies, Robustness.KilledGroundStation...). A
           recorder the simulator waited for still has tick 0 when its side
           of the match completes late: a Fast DDS reader asks for every
           batch of the first heartbeat's range, and the writer keeps, for a
           reader it had matched, every batch written since. -->
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>64</max_samples><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>2</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="swarm_mission_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- A sample sent while the reader's side of a new match is not set up
           yet is only repaired at the next periodic heartbeat: with Fast DDS'
           default 3 s a restarted agent got its mission 4.6 s late (measured).
           Heartbeats are only sent while a reader has not acknowledged. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="swarm_mission_reader">
      <topic>  <!-- allocated_samples: as swarm_stream_reader (100 x 131 KB for the formation) -->
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="swarm_event_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>  <!-- as swarm_mission_writer: a failsafe event reaches a new recorder at once -->
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="swarm_event_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
