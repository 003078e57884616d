/* A lab's acquisition loop publishing surface EMG to myofemd, in plain C on Cyclone DDS's C
 * API and myofem's generated types (msgs/idl/EmgFrame.idl). Replace read_adc() with your
 * device's driver call; everything else is what the wire contract asks for.
 *
 *   build:  see docs/acquisition.md (CMake: target myofem_emg_publisher_c)
 *   run:    CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml \
 *           build/msgs/examples/myofem_emg_publisher_c emg0 10 0  (stream, seconds, domain)
 */
#include <dds/dds.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "EmgFrame.h"
#include "EmgStreamInfo.h"

enum { kChannels = 2, kRateHz = 2000, kBlock = 20 }; /* 20 samples = 10 ms per frame */

/* Stand-in for the device: fills `block` samples x kChannels, channel-interleaved, in volts. */
static void read_adc(float* out, int block, long first_sample) {
  for (int i = 0; i < block; ++i)
    for (int c = 0; c < kChannels; ++c) {
      const double t = (double)(first_sample + i) / kRateHz;
      const double envelope = 0.5 - 0.5 * cos(2 * M_PI * 0.25 * t); /* a slow contraction */
      out[i * kChannels + c] = (float)(1e-3 * envelope * sin(2 * M_PI * (80.0 + 40 * c) * t));
    }
}

static dds_qos_t* qos(int transient_local, int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

int main(int argc, char** argv) {
  const char* stream = argc > 1 ? argv[1] : "emg0";
  const double seconds = argc > 2 ? atof(argv[2]) : 10.0;
  const dds_domainid_t domain = argc > 3 ? (dds_domainid_t)atoi(argv[3]) : DDS_DOMAIN_DEFAULT;
  char frame_topic[128], info_topic[160];
  snprintf(frame_topic, sizeof frame_topic, "rt/myofem/emg/%s", stream);
  snprintf(info_topic, sizeof info_topic, "rt/myofem/emg/%s/info", stream);

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  dds_qos_t* frame_qos = qos(0, 256); /* the contract: reliable, keep-last 256 */
  dds_qos_t* info_qos = qos(1, 1);    /* reliable, transient-local: late joiners get it */
  const dds_entity_t ft = dds_create_topic(participant, &myofem_msg_dds__EmgFrame__desc, frame_topic, NULL, NULL);
  const dds_entity_t it = dds_create_topic(participant, &myofem_msg_dds__EmgStreamInfo__desc, info_topic, NULL, NULL);
  const dds_entity_t frames = dds_create_writer(participant, ft, frame_qos, NULL);
  const dds_entity_t info_writer = dds_create_writer(participant, it, info_qos, NULL);
  dds_delete_qos(frame_qos);
  dds_delete_qos(info_qos);
  if (ft < 0 || it < 0 || frames < 0 || info_writer < 0) {
    fprintf(stderr, "creating the writers failed\n");
    return 1;
  }

  char* labels[kChannels] = {"biceps", "triceps"};
  myofem_msg_dds__EmgStreamInfo_ info = {0};
  info.stream = (char*)stream;
  info.sample_rate_hz = kRateHz;
  info.channel_count = kChannels;
  info.channel_labels._buffer = labels;
  info.channel_labels._length = info.channel_labels._maximum = kChannels;
  info.units = "V";
  info.device = "example C acquisition loop";
  dds_write(info_writer, &info);

  /* Frames written before a reader has matched are gone (volatile): wait up to 5 s for one. */
  for (int i = 0; i < 500; ++i) {
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(frames, &st) >= 0 && st.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(10));
  }

  float samples[kBlock * kChannels];
  myofem_msg_dds__EmgFrame_ frame = {0};
  frame.sample_rate_hz = kRateHz;
  frame.channel_count = kChannels;
  frame.samples._buffer = samples;
  frame.samples._length = frame.samples._maximum = kBlock * kChannels;
  frame.samples._release = false;

  /* Source time: the device's sample counter, so consecutive frames are exactly contiguous
   * (t0 of frame k+1 = t0 of frame k + kBlock / kRateHz); myofemd fills gaps and rejects
   * repeats by this clock. Here it starts at the wall clock of the first sample. */
  struct timespec now;
  clock_gettime(CLOCK_REALTIME, &now);
  const long long t_start_ns = (long long)now.tv_sec * 1000000000LL + now.tv_nsec;
  clock_gettime(CLOCK_MONOTONIC, &now);
  const long frames_total = (long)(seconds * kRateHz / kBlock);
  for (long k = 0; k < frames_total; ++k) {
    /* A real loop blocks in the driver until the block is acquired; this one sleeps. */
    struct timespec due = now;
    const long long offset = (long long)(k + 1) * kBlock * 1000000000LL / kRateHz;
    due.tv_sec += (time_t)(offset / 1000000000LL);
    due.tv_nsec += (long)(offset % 1000000000LL);
    if (due.tv_nsec >= 1000000000L) {
      due.tv_sec += 1;
      due.tv_nsec -= 1000000000L;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, NULL);
    read_adc(samples, kBlock, k * kBlock);
    frame.seq = (unsigned long long)k;
    frame.t0_ns = t_start_ns + (long long)k * kBlock * 1000000000LL / kRateHz;
    const dds_return_t rc = dds_write(frames, &frame);
    if (rc < 0) fprintf(stderr, "frame %ld: %s\n", k, dds_strretcode(rc));
  }
  dds_wait_for_acks(frames, DDS_SECS(2));
  printf("published %ld frames of %d x %d samples on %s\n", frames_total, kBlock, kChannels, frame_topic);
  dds_delete(participant);
  return 0;
}
