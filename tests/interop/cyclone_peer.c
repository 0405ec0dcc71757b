/* A swarm peer on Eclipse Cyclone DDS, written against the contract alone:
 * its types come from idl/swarm.idl compiled by Cyclone's idlc at build time,
 * nothing from the Fast DDS side is linked. It joins a flying swarm as a
 * lockstep recorder would (a reliable state reader, and it acknowledges every
 * state tick on swarm/recorder_ack, so the simulator never runs more than its
 * window ahead of it; it sees every tick),
 * and checks what another vendor must be able to do (docs/interop.md):
 *
 *   - read every swarm/state tick and write it as the recorder's states.csv
 *     writes it (--states FILE), so the two files can be compared byte for byte;
 *   - read the mission (goal, formation, obstacles) and the world info as a
 *     late joiner (reliable, transient-local);
 *   - publish a goal (--goal X,Y at --goal-tick) that the swarm applies: the
 *     simulator's SwarmState.goal_revision reaches it, and in lockstep no agent
 *     answers a tick before holding that revision;
 *   - publish an out-of-limits goal (--bad-goal-tick) that every process
 *     refuses: goal_revision never reaches it, every agent counts a rejected
 *     sample in its AgentStatus;
 *   - read one vehicle's view (--view-of ID, swarm/vehicle_<ID>/view): its own
 *     state at each tick equals that vehicle's entry of swarm/state at the same
 *     tick, its neighbours are other vehicles in ascending id, none from a
 *     later tick;
 *   - see that every swarm endpoint announces data representation XCDR1 only.
 *
 * Transport: whatever CYCLONEDDS_URI configures (tests/interop/cyclone_udp.xml
 * for the swarm's --transport udp, cyclone_lan.xml for lan).
 * --ros2-names: the topic and type names of the swarm's --ros2-names option
 * (rt/swarm/state, swarm_msgs::msg::dds_::SwarmState_), as a ROS 2 node on
 * rmw_cyclonedds_cpp would use them.
 *
 * Prints one "cyclone: ..." line per finding; exit 0 when every check held,
 * 1 when one failed or the swarm was not found, 2 on bad usage. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "swarm.h" /* idlc's output for idl/swarm.idl */

#define MAX_VEHICLE_ID 4096 /* agent statuses are tracked for vehicle ids 1..this */

typedef struct {
  int domain;
  bool ros2_names;
  const char *states_path;
  double goal_x, goal_y;
  bool has_goal;
  long goal_tick;     /* publish the goal when this tick arrives */
  long bad_goal_tick; /* publish the out-of-limits goal when this tick arrives (after the goal applied) */
  double timeout_s;   /* wall seconds for the whole run */
  double idle_s;      /* wall seconds without a state after the first: the flight ended */
  long min_ticks;     /* fewer distinct ticks than this is a failure */
  bool ack;           /* acknowledge ticks as a lockstep recorder */
  long view_of;       /* read this vehicle's view topic too; 0: none */
} Options;

static int failures = 0;
static void check(bool ok, const char *what) {
  printf("cyclone: %s %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int usage(const char *msg) {
  fprintf(stderr,
          "cyclone_peer: %s\n"
          "usage: cyclone_peer --domain D [--ros2-names] [--states FILE] [--goal X,Y --goal-tick T]\n"
          "                    [--bad-goal-tick T] [--min-ticks N] [--no-ack] [--view-of ID] [--timeout S] [--idle S]\n"
          "  transport: CYCLONEDDS_URI (tests/interop/cyclone_udp.xml, cyclone_lan.xml)\n",
          msg);
  return 2;
}

/* Strict number parsing: the whole text, finite. */
static bool parse_double(const char *text, double *out) {
  char *end = NULL;
  errno = 0;
  const double v = strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !isfinite(v)) return false;
  *out = v;
  return true;
}
static bool parse_long(const char *text, long *out) {
  char *end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < 0) return false;
  *out = v;
  return true;
}

static int parse_options(int argc, char **argv, Options *o) {
  memset(o, 0, sizeof *o);
  o->domain = -1;
  o->goal_tick = -1;
  o->bad_goal_tick = -1;
  o->timeout_s = 120.0;
  o->idle_s = 5.0;
  o->ack = true;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    long l;
    if (strcmp(a, "--ros2-names") == 0) { o->ros2_names = true; continue; }
    if (strcmp(a, "--no-ack") == 0) { o->ack = false; continue; }
    if (strcmp(a, "--help") == 0) { usage("help"); return 0; }
    if (!v) return usage("an option without its value (or an unknown flag)");
    ++i;
    if (strcmp(a, "--domain") == 0) {
      if (!parse_long(v, &l) || l > 232) return usage("--domain: a whole number 0..232");
      o->domain = (int)l;
    } else if (strcmp(a, "--states") == 0) {
      o->states_path = v;
    } else if (strcmp(a, "--goal") == 0) {
      char buf[128];
      snprintf(buf, sizeof buf, "%s", v);
      char *comma = strchr(buf, ',');
      if (!comma) return usage("--goal: X,Y");
      *comma = '\0';
      if (!parse_double(buf, &o->goal_x) || !parse_double(comma + 1, &o->goal_y)) return usage("--goal: X,Y (finite numbers)");
      o->has_goal = true;
    } else if (strcmp(a, "--goal-tick") == 0) {
      if (!parse_long(v, &o->goal_tick)) return usage("--goal-tick: a tick number");
    } else if (strcmp(a, "--bad-goal-tick") == 0) {
      if (!parse_long(v, &o->bad_goal_tick)) return usage("--bad-goal-tick: a tick number");
    } else if (strcmp(a, "--min-ticks") == 0) {
      if (!parse_long(v, &o->min_ticks)) return usage("--min-ticks: a count");
    } else if (strcmp(a, "--view-of") == 0) {
      if (!parse_long(v, &o->view_of) || o->view_of == 0 || o->view_of > 0xffffffffL) return usage("--view-of: a vehicle id >= 1");
    } else if (strcmp(a, "--timeout") == 0) {
      if (!parse_double(v, &o->timeout_s) || o->timeout_s <= 0) return usage("--timeout: seconds > 0");
    } else if (strcmp(a, "--idle") == 0) {
      if (!parse_double(v, &o->idle_s) || o->idle_s <= 0) return usage("--idle: seconds > 0");
    } else {
      return usage("unknown option");
    }
  }
  if (o->domain < 0) return usage("--domain is required");
  if (o->has_goal != (o->goal_tick >= 0)) return usage("--goal and --goal-tick go together");
  if (o->bad_goal_tick >= 0 && !o->has_goal) return usage("--bad-goal-tick needs --goal (it follows the goal)");
  return -1;
}

/* ---- Names ----------------------------------------------------------------
 * Default: the IDL's topic names and idlc's type names (swarm::msg::v2::X).
 * --ros2-names: "rt/" + topic, and ROS 2's DDS type name of package swarm_msgs,
 * swarm_msgs::msg::dds_::X_ (what rmw_cyclonedds_cpp registers for a .msg X). */
typedef struct {
  dds_topic_descriptor_t *desc; /* a copy, with the type name to use (its members are const: built, not assigned) */
  char type_name[128];
  char topic_name[128];
} NamedType;

static void name_type(NamedType *t, const dds_topic_descriptor_t *desc, const char *topic, bool ros2) {
  if (ros2) {
    const char *last = strrchr(desc->m_typename, ':');
    snprintf(t->type_name, sizeof t->type_name, "swarm_msgs::msg::dds_::%s_", last ? last + 1 : desc->m_typename);
    snprintf(t->topic_name, sizeof t->topic_name, "rt/%s", topic);
  } else {
    snprintf(t->type_name, sizeof t->type_name, "%s", desc->m_typename);
    snprintf(t->topic_name, sizeof t->topic_name, "%s", topic);
  }
  /* idlc's type information names the IDL's type; a ROS 2 peer sends its own
   * or none. Without it Cyclone matches on the type name, as Fast DDS 2.9 does. */
  const struct dds_type_meta_ser none = {NULL, 0};
  const dds_topic_descriptor_t copy = {
      .m_size = desc->m_size,
      .m_align = desc->m_align,
      .m_flagset = ros2 ? (desc->m_flagset & ~(uint32_t)DDS_TOPIC_XTYPES_METADATA) : desc->m_flagset,
      .m_nkeys = desc->m_nkeys,
      .m_typename = t->type_name,
      .m_keys = desc->m_keys,
      .m_nops = desc->m_nops,
      .m_ops = desc->m_ops,
      .m_meta = desc->m_meta,
      .type_information = ros2 ? none : desc->type_information,
      .type_mapping = ros2 ? none : desc->type_mapping,
      .restrict_data_representation = desc->restrict_data_representation};
  t->desc = malloc(sizeof *t->desc);
  if (!t->desc) exit(1);
  memcpy(t->desc, &copy, sizeof copy);
}

static dds_entity_t make_topic(dds_entity_t pp, NamedType *t) {
  const dds_entity_t topic = dds_create_topic(pp, t->desc, t->topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cyclone_peer: cannot create topic %s: %s\n", t->topic_name, dds_strretcode(topic));
    exit(1);
  }
  return topic;
}

/* QoS as idl/qos_profiles.xml defines them, plus data representation XCDR1
 * only: the wire format of the contract (idl/swarm.idl). */
static dds_qos_t *qos_of(bool reliable, bool transient_local, int32_t depth, bool keep_all, bool liveliness_1s) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (keep_all)
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  if (liveliness_1s) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

// A reader or writer created from `q` (freed here); a failure ends the peer.
static dds_entity_t checked(dds_entity_t e, dds_qos_t *q, const char *what) {
  dds_delete_qos(q);
  if (e < 0) {
    fprintf(stderr, "cyclone_peer: cannot create a %s: %s\n", what, dds_strretcode(e));
    exit(1);
  }
  return e;
}

static dds_entity_t make_reader(dds_entity_t pp, dds_entity_t topic, dds_qos_t *q) {
  return checked(dds_create_reader(pp, topic, q, NULL), q, "reader");
}

static dds_entity_t make_writer(dds_entity_t pp, dds_entity_t topic, dds_qos_t *q) {
  return checked(dds_create_writer(pp, topic, q, NULL), q, "writer");
}

static const char *mode_name(swarm_msg_v2_VehicleMode m) {
  switch (m) {
    case swarm_msg_v2_VEHICLE_WAITING: return "waiting";
    case swarm_msg_v2_VEHICLE_ACTIVE: return "active";
    case swarm_msg_v2_VEHICLE_FAILSAFE: return "failsafe";
  }
  return "unknown";
}

/* The recorder's number format (ground_station/recorder.cpp csv(): 9
 * significant digits, an empty field for a non-finite value). */
static void csv(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.9g", v);
}

static void write_state(FILE *f, const swarm_msg_v2_SwarmState *s) {
  for (uint32_t i = 0; i < s->vehicles._length; ++i) {
    const swarm_msg_v2_VehicleState *v = &s->vehicles._buffer[i];
    csv(f, s->sim_time);
    fprintf(f, ",%" PRIu32 ",", v->vehicle_id);
    csv(f, v->position.x); fputc(',', f);
    csv(f, v->position.y); fputc(',', f);
    csv(f, v->position.z); fputc(',', f);
    csv(f, v->velocity.x); fputc(',', f);
    csv(f, v->velocity.y); fputc(',', f);
    csv(f, v->velocity.z); fputc(',', f);
    csv(f, v->euler.x); fputc(',', f);
    csv(f, v->euler.y); fputc(',', f);
    csv(f, v->euler.z);
    fprintf(f, ",%s\n", mode_name(v->mode));
  }
}

/* Every discovered endpoint on the swarm's topics must offer or request XCDR1
 * only. Cyclone reports the specification's default (XCDR1) for an endpoint
 * that states nothing, so this finds an endpoint that offers or accepts XCDR2
 * (its own default for appendable types), not a missing statement; that the
 * swarm states it is tested from Fast DDS (tests/interop/test_wire_format.cpp). */
static void check_representations(dds_entity_t builtin, const char *kind, bool ros2, int *seen, int *good) {
  void *samples[64] = {NULL};
  dds_sample_info_t infos[64];
  samples[0] = NULL; /* loan */
  const int n = dds_read(builtin, samples, infos, 64, 64);
  for (int i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const dds_builtintopic_endpoint_t *e = samples[i];
    const char *prefix = ros2 ? "rt/swarm/" : "swarm/";
    if (strncmp(e->topic_name, prefix, strlen(prefix)) != 0) continue;
    /* Our own endpoints are in the list too; they state XCDR1 as well. */
    uint32_t count = 0;
    dds_data_representation_id_t *values = NULL;
    const bool present = dds_qget_data_representation(e->qos, &count, &values);
    const bool xcdr1_only = present && count == 1 && values[0] == DDS_DATA_REPRESENTATION_XCDR1;
    ++*seen;
    if (xcdr1_only) {
      ++*good;
    } else {
      printf("cyclone: %s on %s (type %s) announces %s\n", kind, e->topic_name, e->type_name,
             present ? (count == 0 ? "an empty representation list" : "other representations than XCDR1 alone")
                     : "no data representation (the XCDR1 default, not stated)");
    }
    dds_free(values);
  }
  if (n > 0) dds_return_loan(builtin, samples, n);
}

/* One vehicle's view against the states: the views' own states by tick (a
 * ring deeper than any lag between a view and the batch holding its tick). */
enum { VIEW_RING = 4096 };
typedef struct {
  bool has[VIEW_RING];
  uint64_t tick[VIEW_RING];
  swarm_msg_v2_VehicleState own[VIEW_RING];
  long views, malformed, compared, equal;
} ViewCheck;

static bool same_vec(const swarm_msg_v2_Vec3 *a, const swarm_msg_v2_Vec3 *b) {
  return a->x == b->x && a->y == b->y && a->z == b->z;
}
static bool same_state(const swarm_msg_v2_VehicleState *a, const swarm_msg_v2_VehicleState *b) {
  return a->vehicle_id == b->vehicle_id && same_vec(&a->position, &b->position) && same_vec(&a->velocity, &b->velocity) &&
         same_vec(&a->euler, &b->euler) && same_vec(&a->euler_rates, &b->euler_rates) && a->mode == b->mode;
}

static void take_view(ViewCheck *c, const swarm_msg_v2_VehicleView *v, uint32_t id) {
  ++c->views;
  bool ok = v->own.vehicle_id == id;
  uint32_t previous = 0;
  for (uint32_t k = 0; k < v->neighbours._length; ++k) {
    const swarm_msg_v2_NeighbourState *n = &v->neighbours._buffer[k];
    ok = ok && n->state.vehicle_id > previous && n->state.vehicle_id != id && n->state_tick <= v->tick;
    previous = n->state.vehicle_id;
  }
  if (!ok) {
    if (c->malformed++ < 3)
      printf("cyclone: view of tick %" PRIu64 " malformed: own id %" PRIu32 ", %" PRIu32 " neighbours\n", v->tick, v->own.vehicle_id,
             v->neighbours._length);
    return;
  }
  const size_t slot = (size_t)(v->tick % VIEW_RING);
  c->has[slot] = true;
  c->tick[slot] = v->tick;
  c->own[slot] = v->own;
}

static void compare_view(ViewCheck *c, const swarm_msg_v2_SwarmState *s, uint32_t id) {
  const size_t slot = (size_t)(s->tick % VIEW_RING);
  if (!c->has[slot] || c->tick[slot] != s->tick) return; /* no view of this tick (lost, or not yet taken) */
  for (uint32_t i = 0; i < s->vehicles._length; ++i) {
    if (s->vehicles._buffer[i].vehicle_id != id) continue;
    ++c->compared;
    if (same_state(&c->own[slot], &s->vehicles._buffer[i]))
      ++c->equal;
    else if (c->compared - c->equal <= 3)
      printf("cyclone: view of tick %" PRIu64 ": own state differs from swarm/state's vehicle %" PRIu32 "\n", s->tick, id);
    return;
  }
}

int main(int argc, char **argv) {
  Options o;
  const int parsed = parse_options(argc, argv, &o);
  if (parsed >= 0) return parsed;
  setvbuf(stdout, NULL, _IOLBF, 0);

  FILE *states_file = NULL;
  if (o.states_path) {
    states_file = fopen(o.states_path, "w");
    if (!states_file) {
      fprintf(stderr, "cyclone_peer: cannot write %s: %s\n", o.states_path, strerror(errno));
      return 1;
    }
    fprintf(states_file, "t,id,x,y,z,vx,vy,vz,phi,theta,psi,mode\n");
  }

  const dds_entity_t pp = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone_peer: cannot create a participant on domain %d: %s (CYCLONEDDS_URI?)\n", o.domain,
            dds_strretcode(pp));
    return 1;
  }

  NamedType t_state, t_ack, t_goal, t_formation, t_obstacles, t_info, t_status;
  /* A recorder (--ack) reads the reliable batches every tick is in, as the
   * ground station's recorder does; otherwise the live swarm/state stream. */
  if (o.ack)
    name_type(&t_state, &swarm_msg_v2_SwarmStateBatch_desc, swarm_msg_kTopicStateBatch, o.ros2_names);
  else
    name_type(&t_state, &swarm_msg_v2_SwarmState_desc, swarm_msg_kTopicSwarmState, o.ros2_names);
  name_type(&t_ack, &swarm_msg_v2_RecorderAck_desc, swarm_msg_kTopicRecorderAck, o.ros2_names);
  name_type(&t_goal, &swarm_msg_v2_Goal_desc, swarm_msg_kTopicGoal, o.ros2_names);
  name_type(&t_formation, &swarm_msg_v2_Formation_desc, swarm_msg_kTopicFormation, o.ros2_names);
  name_type(&t_obstacles, &swarm_msg_v2_ObstacleSet_desc, swarm_msg_kTopicObstacles, o.ros2_names);
  name_type(&t_info, &swarm_msg_v2_WorldInfo_desc, swarm_msg_kTopicWorldInfo, o.ros2_names);
  name_type(&t_status, &swarm_msg_v2_AgentStatus_desc, swarm_msg_kTopicAgentStatus, o.ros2_names);
  printf("cyclone: domain %d, state topic %s, type %s\n", o.domain, t_state.topic_name, t_state.type_name);

  /* Streams: best-effort, volatile (swarm_stream_*); as a recorder (--ack)
   * the batch reader is reliable and keep-all like the recorder's
   * (swarm_batch_reader) and transient-local where that one is volatile: a
   * Cyclone volatile reader whose side of the match completes late starts at
   * the writer's newest batch, and this recorder must have tick 0; the
   * writer keeps 64 batches for it. The simulator no longer waits for every tick's
   * acknowledgement, so a lost sample is repaired by DDS, not by a resend.
   * Mission and world info: reliable, transient-local, depth 1 (swarm_mission_*). */
  const dds_entity_t state_reader = make_reader(pp, make_topic(pp, &t_state), qos_of(o.ack, o.ack, 0, true, false));
  const dds_entity_t status_reader = make_reader(pp, make_topic(pp, &t_status), qos_of(false, false, 0, true, false));
  const dds_entity_t goal_topic = make_topic(pp, &t_goal);
  const dds_entity_t goal_reader = make_reader(pp, goal_topic, qos_of(true, true, 1, false, false));
  const dds_entity_t formation_reader = make_reader(pp, make_topic(pp, &t_formation), qos_of(true, true, 1, false, false));
  const dds_entity_t obstacle_reader = make_reader(pp, make_topic(pp, &t_obstacles), qos_of(true, true, 1, false, false));
  const dds_entity_t info_reader = make_reader(pp, make_topic(pp, &t_info), qos_of(true, true, 1, false, false));
  /* The ack writer is what makes us a lockstep recorder: the simulator lets
   * every live writer on swarm/recorder_ack lag at most its window
   * (swarm_msg_kRecorderWindowTicks) before it waits (liveliness automatic,
   * 1 s lease). We acknowledge every tick, more often than needed. */
  dds_entity_t ack_writer = 0;
  if (o.ack) ack_writer = make_writer(pp, make_topic(pp, &t_ack), qos_of(false, false, 1, false, true));
  /* One vehicle's view (swarm_vehicle_reader: best-effort, volatile; keep-all
   * here, so no view is overwritten between two takes). */
  dds_entity_t view_reader = 0;
  static ViewCheck view_check;
  if (o.view_of) {
    NamedType t_view;
    char topic[96];
    snprintf(topic, sizeof topic, "%s%ld%s", swarm_msg_kTopicVehiclePrefix, o.view_of, swarm_msg_kTopicViewSuffix);
    name_type(&t_view, &swarm_msg_v2_VehicleView_desc, topic, o.ros2_names);
    view_reader = make_reader(pp, make_topic(pp, &t_view), qos_of(false, false, 0, true, false));
    printf("cyclone: view topic %s, type %s\n", t_view.topic_name, t_view.type_name);
  }
  const dds_entity_t goal_writer = make_writer(pp, goal_topic, qos_of(true, true, 1, false, false));

  const dds_entity_t pub_builtin = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  const dds_entity_t sub_builtin = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);

  const dds_entity_t ws = dds_create_waitset(pp);
  dds_waitset_attach(ws, dds_create_readcondition(state_reader, DDS_ANY_STATE), 0);
  dds_waitset_attach(ws, dds_create_readcondition(status_reader, DDS_ANY_STATE), 0);
  if (view_reader) dds_waitset_attach(ws, dds_create_readcondition(view_reader, DDS_ANY_STATE), 0);

  const double start = now_s();
  double last_state_at = 0;
  long distinct_ticks = 0, duplicates = 0, holes = 0;
  bool have_tick = false;
  uint64_t last_tick = 0;
  uint32_t epoch = 0;
  uint32_t vehicles_seen = 0;
  uint64_t goal_rev_published = 0, bad_rev_published = 0;
  uint64_t goal_applied_tick = 0, max_goal_revision_seen = 0;
  bool goal_applied = false, bad_published = false, lockstep = false;
  uint64_t bad_published_tick = 0;
  /* Per vehicle: samples_rejected before the bad goal, the latest seen, and whether a status came after. */
  uint64_t rejected_before[MAX_VEHICLE_ID + 1] = {0}, rejected_latest[MAX_VEHICLE_ID + 1] = {0};
  bool status_seen[MAX_VEHICLE_ID + 1] = {false};
  bool have_info = false;
  int pubs = 0, pubs_good = 0, subs = 0, subs_good = 0;
  bool representations_checked = false;
  double x_max = 0;

  void *samples[256] = {NULL};
  dds_sample_info_t infos[256];
  enum { MAX_TICKS = 256 * 16 };
  static const swarm_msg_v2_SwarmState *ticks[MAX_TICKS];
  for (;;) {
    const double t = now_s();
    if (t - start > o.timeout_s) {
      printf("cyclone: timeout after %.0f s\n", o.timeout_s);
      break;
    }
    if (last_state_at > 0 && t - last_state_at > o.idle_s) break; /* the flight ended */
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100));

    if (!have_info) {
      samples[0] = NULL; /* loan */
      const int n = dds_take(info_reader, samples, infos, 1, 1);
      if (n > 0 && infos[0].valid_data) {
        const swarm_msg_v2_WorldInfo *w = samples[0];
        x_max = w->x_max;
        have_info = true;
        printf("cyclone: world info: scenario '%s', %" PRIu32 " vehicles, x in [%g, %g], y in [%g, %g], %s\n", w->scenario,
               w->vehicle_ids._length, w->x_min, w->x_max, w->y_min, w->y_max, w->lockstep ? "lockstep" : "realtime");
      }
      if (n > 0) dds_return_loan(info_reader, samples, n);
    }

    samples[0] = NULL; /* loan */

    int n = dds_take(status_reader, samples, infos, 256, 256);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const swarm_msg_v2_AgentStatus *a = samples[i];
      if (a->vehicle_id == 0 || a->vehicle_id > MAX_VEHICLE_ID) continue;
      rejected_latest[a->vehicle_id] = a->samples_rejected;
      if (!bad_published) rejected_before[a->vehicle_id] = a->samples_rejected;
      status_seen[a->vehicle_id] = true;
    }
    if (n > 0) dds_return_loan(status_reader, samples, n);

    if (view_reader) {
      samples[0] = NULL; /* loan */
      n = dds_take(view_reader, samples, infos, 256, 256);
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) take_view(&view_check, samples[i], (uint32_t)o.view_of);
      if (n > 0) dds_return_loan(view_reader, samples, n);
    }

    samples[0] = NULL; /* loan */

    n = dds_take(state_reader, samples, infos, 256, 256);
    /* The ticks this pass: every state of every batch, or the stream's samples. */
    int nticks = 0;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      if (!o.ack) {
        ticks[nticks++] = samples[i];
        continue;
      }
      const swarm_msg_v2_SwarmStateBatch *b = samples[i];
      for (uint32_t k = 0; k < b->states._length && nticks < MAX_TICKS; ++k) ticks[nticks++] = &b->states._buffer[k];
      /* Acknowledge as the recorder does: the last tick of each batch, on arrival. */
      if (b->states._length > 0 && b->states._buffer[b->states._length - 1].lockstep) {
        swarm_msg_v2_RecorderAck ack = {.world_epoch = b->world_epoch, .tick = b->states._buffer[b->states._length - 1].tick};
        dds_write(ack_writer, &ack);
      }
    }
    for (int i = 0; i < nticks; ++i) {
      const swarm_msg_v2_SwarmState *s = ticks[i];
      last_state_at = now_s();
      if (have_tick && s->world_epoch != epoch) {
        printf("cyclone: the simulator restarted (world epoch %" PRIu32 " -> %" PRIu32 ")\n", epoch, s->world_epoch);
        have_tick = false;
      }
      epoch = s->world_epoch;
      lockstep = s->lockstep;
      if (have_tick && s->tick <= last_tick) {
        ++duplicates;
        continue;
      }
      if (have_tick && s->tick > last_tick + 1) holes += (long)(s->tick - last_tick - 1);
      if (!have_tick && s->tick != 0) printf("cyclone: first state at tick %" PRIu64 " (joined late)\n", s->tick);
      have_tick = true;
      last_tick = s->tick;
      ++distinct_ticks;
      if (s->vehicles._length > vehicles_seen) vehicles_seen = s->vehicles._length;
      if (states_file) write_state(states_file, s);
      if (view_reader) compare_view(&view_check, s, (uint32_t)o.view_of);
      if (!representations_checked && distinct_ticks == 50) {
        /* Mid-flight, while every process's endpoints are known. */
        representations_checked = true;
        check_representations(pub_builtin, "writer", o.ros2_names, &pubs, &pubs_good);
        check_representations(sub_builtin, "reader", o.ros2_names, &subs, &subs_good);
      }
      if (s->goal_revision > max_goal_revision_seen) max_goal_revision_seen = s->goal_revision;

      if (o.has_goal && goal_rev_published == 0 && s->tick >= (uint64_t)o.goal_tick) {
        /* The next revision of the goal the simulator holds (a higher one replaces it). */
        swarm_msg_v2_Goal g = {.revision = s->goal_revision + 1, .x = o.goal_x, .y = o.goal_y, .active = true};
        const dds_return_t rc = dds_write(goal_writer, &g);
        goal_rev_published = g.revision;
        printf("cyclone: published goal revision %" PRIu64 " (%g, %g) at tick %" PRIu64 ": %s\n", g.revision, g.x, g.y,
               s->tick, dds_strretcode(rc));
      }
      if (goal_rev_published && !goal_applied && s->goal_revision >= goal_rev_published) {
        goal_applied = true;
        goal_applied_tick = s->tick;
        printf("cyclone: the simulator holds goal revision %" PRIu64 " from tick %" PRIu64 "\n", s->goal_revision, s->tick);
      }
      if (goal_applied && !bad_published && o.bad_goal_tick >= 0 && s->tick >= (uint64_t)o.bad_goal_tick) {
        /* Out of the world limits: every process validates a goal and must refuse it. */
        swarm_msg_v2_Goal g = {.revision = s->goal_revision + 1, .x = (have_info ? x_max : 1e3) + 100.0, .y = 0.0, .active = true};
        const dds_return_t rc = dds_write(goal_writer, &g);
        bad_rev_published = g.revision;
        bad_published = true;
        bad_published_tick = s->tick;
        printf("cyclone: published out-of-limits goal revision %" PRIu64 " (%g, %g) at tick %" PRIu64 ": %s\n", g.revision,
               g.x, g.y, s->tick, dds_strretcode(rc));
      }
    }
    if (n > 0) dds_return_loan(state_reader, samples, n);
  }

  /* ---- Findings ---- */
  char line[512];
  snprintf(line, sizeof line, "states: %ld distinct ticks (last %" PRIu64 "), %u vehicles, %ld missing, %ld resent (%s)",
           distinct_ticks, last_tick, vehicles_seen, holes, duplicates, lockstep ? "lockstep" : "realtime");
  check(distinct_ticks > 0 && distinct_ticks >= o.min_ticks && holes == 0, line);
  check(have_info, "world info read (reliable, transient-local, late join)");

  /* The mission, as a late joiner sees it now. */
  samples[0] = NULL; /* loan */
  int n = dds_read(goal_reader, samples, infos, 1, 1);
  if (n > 0 && infos[0].valid_data) {
    const swarm_msg_v2_Goal *g = samples[0];
    snprintf(line, sizeof line, "mission goal: revision %" PRIu64 " (%g, %g) %s", g->revision, g->x, g->y,
             g->active ? "active" : "inactive");
    check(true, line);
  } else {
    check(false, "mission goal read");
  }
  if (n > 0) dds_return_loan(goal_reader, samples, n);
  samples[0] = NULL; /* loan */
  n = dds_read(formation_reader, samples, infos, 1, 1);
  if (n > 0 && infos[0].valid_data) {
    const swarm_msg_v2_Formation *f = samples[0];
    snprintf(line, sizeof line, "mission formation: revision %" PRIu64 " '%s', %" PRIu32 " members, leader %" PRIu32
             ", %" PRIu32 " edges, first %g m, K %g, b %g",
             f->revision, f->name, f->member_ids._length, f->leader_id, f->edges._length,
             f->edges._length ? f->edges._buffer[0].distance : 0.0, f->gain_k, f->gain_b);
    check(f->member_ids._length == vehicles_seen && f->edges._length > 0, line);
  } else {
    check(false, "mission formation read");
  }
  if (n > 0) dds_return_loan(formation_reader, samples, n);
  samples[0] = NULL; /* loan */
  n = dds_read(obstacle_reader, samples, infos, 1, 1);
  if (n > 0 && infos[0].valid_data) {
    const swarm_msg_v2_ObstacleSet *s = samples[0];
    snprintf(line, sizeof line, "mission obstacles: revision %" PRIu64 ", %" PRIu32 " obstacles", s->revision, s->obstacles._length);
    check(true, line);
  } else {
    check(false, "mission obstacles read");
  }
  if (n > 0) dds_return_loan(obstacle_reader, samples, n);

  if (o.has_goal) {
    snprintf(line, sizeof line, "goal revision %" PRIu64 " applied by the simulator (from tick %" PRIu64 ")", goal_rev_published,
             goal_applied_tick);
    check(goal_rev_published > 0 && goal_applied, line);
  }
  if (o.bad_goal_tick >= 0) {
    snprintf(line, sizeof line, "out-of-limits goal revision %" PRIu64 " (published at tick %" PRIu64 ") refused by the simulator: "
             "highest goal revision in its states %" PRIu64 " through tick %" PRIu64,
             bad_rev_published, bad_published_tick, max_goal_revision_seen, last_tick);
    check(bad_published && max_goal_revision_seen < bad_rev_published && last_tick > bad_published_tick + 100, line);
    int agents = 0, refused = 0;
    for (uint32_t id = 1; id <= MAX_VEHICLE_ID; ++id) {
      if (!status_seen[id]) continue;
      ++agents;
      if (rejected_latest[id] > rejected_before[id]) ++refused;
      printf("cyclone: agent %" PRIu32 " samples_rejected %" PRIu64 " -> %" PRIu64 "\n", id, rejected_before[id], rejected_latest[id]);
    }
    snprintf(line, sizeof line, "out-of-limits goal refused by %d of %d agents (AgentStatus.samples_rejected)", refused, agents);
    check(bad_published && agents > 0 && refused == agents, line);
  }

  if (view_reader) {
    snprintf(line, sizeof line, "view of vehicle %ld: %ld views (%ld malformed), %ld compared with swarm/state at the same tick, "
             "%ld equal", o.view_of, view_check.views, view_check.malformed, view_check.compared, view_check.equal);
    /* Best-effort views: not every tick's arrives; at least half must, and every one compared must agree. */
    check(view_check.malformed == 0 && view_check.compared > 0 && view_check.compared >= distinct_ticks / 2 &&
              view_check.equal == view_check.compared, line);
  }

  snprintf(line, sizeof line, "data representation XCDR1 stated by %d of %d writers and %d of %d readers on the swarm's topics",
           pubs_good, pubs, subs_good, subs);
  check(pubs > 0 && subs > 0 && pubs_good == pubs && subs_good == subs, line);

  if (states_file) fclose(states_file);
  dds_delete(pp);
  printf("cyclone: %s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
