/* A Cyclone DDS participant standing in for a ROS 2 tool on Cyclone (rmw_cyclonedds), against
 * engrais-host's Fast DDS:
 *   cyclone_interop read DOMAIN SCANS STATES SECONDS
 *     reads rt/front/scan (sensor_msgs::msg::dds_::LaserScan_) and rt/nav/state
 *     (engrais_msgs::msg::dds_::NavState_), prints what it decoded, and exits 0 once it has
 *     SCANS scans and STATES states, 1 if SECONDS pass first;
 *   cyclone_interop write DOMAIN COUNT SECONDS
 *     publishes COUNT engrais_msgs::msg::dds_::Count_ on rt/demo/count (reliable, transient
 *     local, as launch_cfg/demo.yaml declares it) once a reader has matched, then waits SECONDS
 *     for it to acknowledge them all;
 *   cyclone_interop mode DOMAIN MODE SECONDS
 *     publishes one engrais_msgs::msg::dds_::DriveMode_ (0 manual, 1 automatic) on
 *     rt/teleop/mode (reliable, transient local) once a reader has matched: an operator's
 *     command from a ROS 2 tool;
 *   cyclone_interop intrude DOMAIN SECONDS
 *     for SECONDS, reads rt/front/scan and publishes an engrais_msgs::msg::dds_::WheelCommand_
 *     (frame_id "intruder") on rt/wheels/command every 50 ms (reliable, volatile, as the graphs
 *     declare it) whether or not a reader matched: an unauthenticated participant trying to read
 *     the scans and drive the wheels. Prints the scans received, the commands written and the
 *     most readers its writer matched; exits 0 (what it achieved is the caller's to judge).
 * Bad arguments: exit 2. Cyclone's own configuration (the test's CYCLONEDDS_URI) keeps it on
 * loopback. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ros2_types.h"

static long parse_count(const char* text, long max) {
  char* end = NULL;
  const long v = strtol(text, &end, 10);
  return (end && *end == '\0' && v >= 0 && v <= max) ? v : -1;
}

static int fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_interop: %s: %s\n", what, dds_strretcode(rc));
  return 1;
}

/* A reader (or a writer) of topic `name` with `qos`, or the error (negative) Cyclone gave. */
static dds_entity_t endpoint(dds_entity_t participant, const dds_topic_descriptor_t* type,
                             const char* name, const dds_qos_t* qos, int writer) {
  const dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  if (topic < 0) return topic;
  return writer ? dds_create_writer(participant, topic, qos, NULL)
                : dds_create_reader(participant, topic, qos, NULL);
}

static int do_read(dds_entity_t participant, long scans, long states, long seconds) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t scan_reader =
      endpoint(participant, &sensor_msgs_msg_dds__LaserScan__desc, "rt/front/scan", qos, 0);
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t state_reader =
      endpoint(participant, &engrais_msgs_msg_dds__NavState__desc, "rt/nav/state", qos, 0);
  dds_delete_qos(qos);
  if (scan_reader < 0) return fail("reader rt/front/scan", scan_reader);
  if (state_reader < 0) return fail("reader rt/nav/state", state_reader);

  long got_scans = 0, got_states = 0;
  const dds_time_t deadline = dds_time() + DDS_SECS(seconds);
  while ((got_scans < scans || got_states < states) && dds_time() < deadline) {
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    if (dds_take(scan_reader, samples, info, 1, 1) > 0) {
      const sensor_msgs_msg_dds__LaserScan_* s = samples[0];
      if (info[0].valid_data) {
        if (got_scans == 0 || got_scans + 1 == scans)
          printf(
              "scan: frame_id %s, stamp %d.%09u, %u ranges, angle %.4f..%.4f, range %.2f..%.2f\n",
              s->header.frame_id, s->header.stamp.sec, s->header.stamp.nanosec, s->ranges._length,
              s->angle_min, s->angle_max, s->range_min, s->range_max);
        ++got_scans;
      }
      dds_return_loan(scan_reader, samples, 1);
    }
    samples[0] = NULL;
    if (dds_take(state_reader, samples, info, 1, 1) > 0) {
      const engrais_msgs_msg_dds__NavState_* n = samples[0];
      if (info[0].valid_data) {
        printf("state: %u, lane %u, %u lines, reason '%s'\n", (unsigned)n->state, n->lane_index,
               n->selected._length, n->reason);
        ++got_states;
      }
      dds_return_loan(state_reader, samples, 1);
    }
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("received %ld scans and %ld states\n", got_scans, got_states);
  return got_scans >= scans && got_states >= states ? 0 : 1;
}

/* A reliable, transient-local writer of `name` once a reader has matched it; negative when
 * none did before `deadline`. */
static dds_entity_t matched_writer(dds_entity_t participant, const dds_topic_descriptor_t* type,
                                   const char* name, int32_t depth, dds_time_t deadline) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  const dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  if (topic < 0) return topic;
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) return writer;
  dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);
  dds_publication_matched_status_t matched = {0};
  while (matched.current_count == 0 && dds_time() < deadline) {
    dds_get_publication_matched_status(writer, &matched);
    dds_sleepfor(DDS_MSECS(20));
  }
  if (matched.current_count == 0) {
    fprintf(stderr, "cyclone_interop: no reader of %s matched\n", name);
    return DDS_RETCODE_TIMEOUT;
  }
  return writer;
}

static char frame_id[] = "cyclone";

static void fill_header(std_msgs_msg_dds__Header_* header) {
  const dds_time_t now = dds_time();
  header->stamp.sec = (int32_t)(now / DDS_NSECS_IN_SEC);
  header->stamp.nanosec = (uint32_t)(now % DDS_NSECS_IN_SEC);
  header->frame_id = frame_id;
}

static int do_mode(dds_entity_t participant, long mode, long seconds) {
  const dds_time_t deadline = dds_time() + DDS_SECS(seconds);
  const dds_entity_t writer = matched_writer(participant, &engrais_msgs_msg_dds__DriveMode__desc,
                                             "rt/teleop/mode", 1, deadline);
  if (writer < 0) return fail("writer rt/teleop/mode", writer);
  engrais_msgs_msg_dds__DriveMode_ m;
  memset(&m, 0, sizeof m);
  fill_header(&m.header);
  m.mode = (uint8_t)mode;
  const dds_return_t rc = dds_write(writer, &m);
  if (rc != DDS_RETCODE_OK) return fail("write", rc);
  const dds_return_t acked = dds_wait_for_acks(writer, deadline - dds_time());
  printf("mode %ld written%s\n", mode, acked == DDS_RETCODE_OK ? ", acknowledged" : "");
  return acked == DDS_RETCODE_OK ? 0 : 1;
}

static char intruder_frame[] = "intruder";

static int do_intrude(dds_entity_t participant, long seconds) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t reader =
      endpoint(participant, &sensor_msgs_msg_dds__LaserScan__desc, "rt/front/scan", qos, 0);
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t writer =
      endpoint(participant, &engrais_msgs_msg_dds__WheelCommand__desc, "rt/wheels/command", qos, 1);
  dds_delete_qos(qos);
  if (reader < 0) return fail("reader rt/front/scan", reader);
  if (writer < 0) return fail("writer rt/wheels/command", writer);
  dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);

  long scans = 0, commands = 0;
  uint32_t most_matched = 0;
  const dds_time_t deadline = dds_time() + DDS_SECS(seconds);
  dds_time_t next_command = dds_time();
  while (dds_time() < deadline) {
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    if (dds_take(reader, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) ++scans;
      dds_return_loan(reader, samples, 1);
    }
    /* Whether or not a reader matched: a writer that waits for one would prove nothing. */
    if (dds_time() >= next_command) {
      engrais_msgs_msg_dds__WheelCommand_ m;
      memset(&m, 0, sizeof m);
      fill_header(&m.header);
      m.header.frame_id = intruder_frame;
      m.left = 0.5;
      m.right = -0.5; /* a spin on the spot */
      const dds_return_t rc = dds_write(writer, &m);
      if (rc != DDS_RETCODE_OK) return fail("write", rc);
      ++commands;
      next_command += DDS_MSECS(50);
    }
    dds_publication_matched_status_t matched = {0};
    dds_get_publication_matched_status(writer, &matched);
    if (matched.current_count > most_matched) most_matched = matched.current_count;
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("received %ld scans; wrote %ld wheel commands; at most %u readers matched\n", scans,
         commands, most_matched);
  return 0;
}

static int do_write(dds_entity_t participant, long count, long seconds) {
  const dds_time_t deadline = dds_time() + DDS_SECS(seconds);
  const dds_entity_t writer = matched_writer(participant, &engrais_msgs_msg_dds__Count__desc,
                                             "rt/demo/count", 1000, deadline);
  if (writer < 0) return fail("writer rt/demo/count", writer);
  for (long i = 1; i <= count; ++i) {
    engrais_msgs_msg_dds__Count_ m;
    memset(&m, 0, sizeof m);
    fill_header(&m.header);
    m.value = (uint64_t)i;
    const dds_return_t rc = dds_write(writer, &m);
    if (rc != DDS_RETCODE_OK) return fail("write", rc);
    dds_sleepfor(DDS_MSECS(2));
  }
  const dds_return_t rc = dds_wait_for_acks(writer, deadline - dds_time());
  printf("wrote %ld counts%s\n", count, rc == DDS_RETCODE_OK ? ", all acknowledged" : "");
  return rc == DDS_RETCODE_OK ? 0 : 1;
}

int main(int argc, char** argv) {
  const int reading = argc == 6 && strcmp(argv[1], "read") == 0;
  const int writing = argc == 5 && strcmp(argv[1], "write") == 0;
  const int moding = argc == 5 && strcmp(argv[1], "mode") == 0;
  const int intruding = argc == 4 && strcmp(argv[1], "intrude") == 0;
  const long domain = argc > 2 ? parse_count(argv[2], 232) : -1;
  const long seconds = argc > 2 ? parse_count(argv[argc - 1], 600) : -1;
  if ((!reading && !writing && !moding && !intruding) || domain < 0 || seconds <= 0) {
    fprintf(stderr,
            "usage: cyclone_interop read DOMAIN SCANS STATES SECONDS\n"
            "       cyclone_interop write DOMAIN COUNT SECONDS\n"
            "       cyclone_interop mode DOMAIN 0|1 SECONDS\n"
            "       cyclone_interop intrude DOMAIN SECONDS\n");
    return 2;
  }
  const long a = intruding ? 0 : parse_count(argv[3], 1000000);
  const long b = reading ? parse_count(argv[4], 1000000) : 0;
  if (a < 0 || b < 0 || (moding && a > 1)) {
    fprintf(stderr, "cyclone_interop: counts must be whole numbers, a mode 0 or 1\n");
    return 2;
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) return fail("participant", participant);
  const int status = reading     ? do_read(participant, a, b, seconds)
                     : moding    ? do_mode(participant, a, seconds)
                     : intruding ? do_intrude(participant, seconds)
                                 : do_write(participant, a, seconds);
  dds_delete(participant);
  return status;
}
