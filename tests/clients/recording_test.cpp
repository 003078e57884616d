// The recording library: what RecordingWriter writes, RecordingReader reads back in time order
// with its samples; the writer's sequence accounting and its rollback; the reader's refusals.
// The recorder, replay and export against real peers and sqlite3 are tests/integration's.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "clients/common/recording_reader.hpp"
#include "clients/common/recording_writer.hpp"
#include "support/temp_dir.hpp"

namespace myofem::clients {
namespace {

namespace fs = std::filesystem;
using namespace recording;

std::vector<uint8_t> bytes_of(const std::vector<float>& v) {
  std::vector<uint8_t> out(v.size() * sizeof(float));
  std::memcpy(out.data(), v.data(), out.size());
  return out;
}

EmgRow emg_row(int topic, uint64_t seq, int64_t t0_ns, const std::vector<float>& samples) {
  EmgRow r{topic, {}, bytes_of(samples), /*receive_ns=*/t0_ns + 1000};
  r.frame.seq = seq;
  r.frame.t0_ns = t0_ns;
  r.frame.sample_rate_hz = 1000;
  r.frame.channel_count = 2;
  return r;
}

fs::path fresh_recording() {
  const fs::path path = test::test_temp_dir("recording") / "r.db";
  fs::remove(path);
  return path;
}

int64_t count_of(RecordingReader& r, const std::string& sql) {
  Statement q(r.database(), sql);
  return q.next() ? q.integer(0) : -1;
}

TEST(Recording, WhatTheWriterWritesTheReaderReadsInTimeOrderWithItsSamples) {
  const fs::path path = fresh_recording();
  {
    RecordingWriter writer(path.string(), "recording_test");
    // Arrival order is not time order: a reader sorts by the frames' source times.
    writer.write({TopicRow{1, "rt/myofem/emg/emg0", "EmgFrame_"},
                  emg_row(1, 0, 2'000'000, {0.1f, -0.2f, 0.3f, -0.4f})});
    writer.write(
        {emg_row(1, 1, 1'000'000, {1e-3f, 2e-3f}),
         TopicRow{2, "rt/myofem/paper/motion", "MotionFrame_"},
         MotionRow{2, 7, 500'000, 100.0, bytes_of({0.25f}), 600'000},
         TopicRow{3, "rt/myofem/arm/joint", "JointState_"},
         // Two steps of a limb, the later written first: read back in time order.
         JointRow{3,
                  6,
                  10'000'000,
                  10'000'000,
                  "elbow",
                  0.2,
                  0.1,
                  -1.5,
                  0.4,
                  true,
                  false,
                  {{"flexor", 10, 0, 8, 6, 0.3, 0.03}, {"extensor", 12, 0, -12, 0, -1.8, -0.15}},
                  11'000'000},
         JointRow{3,
                  5,
                  5'000'000,
                  5'000'000,
                  "elbow",
                  0.1,
                  0.1,
                  2.5,
                  0,
                  true,
                  true,
                  {{"flexor", 50, 0, 40, 30, 2.5, 0.05}, {"extensor", 0, 0, 0, 0, 0, 0}},
                  6'000'000}});
    EXPECT_EQ(writer.counts().at("rt/myofem/emg/emg0").samples, 2u);
  }
  RecordingReader reader(path.string());
  EXPECT_EQ(reader.schema_version(), 5);
  const std::vector<recorded::JointMoment> moments =
      reader.joint_moments(reader.topics_of_type("JointState_").at(0).id);
  ASSERT_EQ(moments.size(), 2u);
  EXPECT_EQ(moments[0].sim_time_ns, 5'000'000);
  EXPECT_EQ(moments[0].net_torque_n_m, 2.5);
  EXPECT_EQ(moments[1].joint, "elbow");
  EXPECT_EQ(moments[1].net_torque_n_m, -1.5);
  {
    Statement q(reader.database(),
                "SELECT muscle, torque_n_m FROM joint_muscle WHERE seq = 6 ORDER BY muscle_index");
    ASSERT_TRUE(q.next());
    EXPECT_EQ(q.text(0), "flexor");
    ASSERT_TRUE(q.next());
    EXPECT_EQ(q.real(1), -1.8);
    EXPECT_FALSE(q.next());
  }
  const std::vector<recorded::Topic> emg = reader.topics_of_type("EmgFrame_");
  ASSERT_EQ(emg.size(), 1u);
  EXPECT_EQ(emg[0].name, "rt/myofem/emg/emg0");
  std::vector<recorded::EmgFrame> frames;
  reader.emg_frames(emg[0].id, [&](const recorded::EmgFrame& f) {
    frames.push_back(f);
    return true;
  });
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].seq, 1u);
  EXPECT_EQ(frames[0].t0_ns, 1'000'000);
  EXPECT_EQ(frames[0].samples, (std::vector<float>{1e-3f, 2e-3f}));
  EXPECT_EQ(frames[1].samples, (std::vector<float>{0.1f, -0.2f, 0.3f, -0.4f}));
  EXPECT_EQ(frames[1].channel_count, 2u);
  EXPECT_EQ(frames[1].sample_rate_hz, 1000);
  std::vector<recorded::MotionFrame> motion;
  reader.motion_frames(0, [&](const recorded::MotionFrame& m) {
    motion.push_back(m);
    return true;
  });
  ASSERT_EQ(motion.size(), 1u);
  EXPECT_EQ(motion[0].topic, "rt/myofem/paper/motion");
  EXPECT_EQ(motion[0].seq, 7u);
  EXPECT_EQ(motion[0].values, (std::vector<float>{0.25f}));
  // The column the schema documents holds samples per channel times channels, as the blob.
  EXPECT_EQ(count_of(reader, "SELECT SUM(sample_count) FROM emg_frame"), 6);
}

TEST(Recording, SequenceBreaksAreCountedAndNotedInTheGapTable) {
  const fs::path path = fresh_recording();
  {
    RecordingWriter writer(path.string(), "recording_test");
    // 0, 1, then 4 (two lost), then 2 (a new publisher: the seq went back).
    writer.write({TopicRow{1, "rt/myofem/emg/emg0", "EmgFrame_"}, emg_row(1, 0, 0, {0, 0}),
                  emg_row(1, 1, 1'000'000, {0, 0}), emg_row(1, 4, 4'000'000, {0, 0}),
                  emg_row(1, 2, 9'000'000, {0, 0})});
    const TopicCount& c = writer.counts().at("rt/myofem/emg/emg0");
    EXPECT_EQ(c.samples, 4u);
    EXPECT_EQ(c.lost, 2u);
    EXPECT_EQ(c.restarts, 1u);
  }
  RecordingReader reader(path.string());
  EXPECT_EQ(count_of(reader,
                     "SELECT lost FROM gap WHERE kind = 'lost' AND seq_before = 1 AND "
                     "seq_after = 4"),
            2);
  EXPECT_EQ(count_of(reader,
                     "SELECT COUNT(*) FROM gap WHERE kind = 'restart' AND seq_before = 4 "
                     "AND seq_after = 2"),
            1);
}

TEST(Recording, AWriteThatFailsLeavesTheFileAndTheCountsAsTheLastWriteLeftThem) {
  const fs::path path = fresh_recording();
  {
    RecordingWriter writer(path.string(), "recording_test");
    writer.write({TopicRow{1, "rt/myofem/emg/emg0", "EmgFrame_"}, emg_row(1, 0, 0, {0, 0})});
    // The second topic row reuses id 1: the insert fails mid-transaction, after a frame.
    EXPECT_THROW(writer.write({emg_row(1, 1, 1'000'000, {0, 0}),
                               TopicRow{1, "rt/myofem/emg/other", "EmgFrame_"}}),
                 std::runtime_error);
    EXPECT_EQ(writer.counts().at("rt/myofem/emg/emg0").samples, 1u);
    // The writer goes on where the failed write started: seq 1 is not a restart.
    writer.write({emg_row(1, 1, 1'000'000, {0, 0})});
    EXPECT_EQ(writer.counts().at("rt/myofem/emg/emg0").samples, 2u);
    EXPECT_EQ(writer.counts().at("rt/myofem/emg/emg0").restarts, 0u);
  }
  RecordingReader reader(path.string());
  EXPECT_EQ(count_of(reader, "SELECT COUNT(*) FROM emg_frame"), 2);
  EXPECT_EQ(count_of(reader, "SELECT COUNT(*) FROM topic"), 1);
}

TEST(Recording, TheReaderRefusesWhatIsNotARecordingItReads) {
  const fs::path path = fresh_recording();
  try {
    RecordingReader missing(path.string());
    FAIL() << "a missing file was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": no such file");
  }
  {
    Database other(path.string(), true);
    other.exec("CREATE TABLE t(x INTEGER)");
  }
  try {
    RecordingReader not_ours(path.string());
    FAIL() << "another program's database was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": not a myofem recording (no meta.schema_version)");
  }
  fs::remove(path);
  { RecordingWriter writer(path.string(), "recording_test"); }
  {
    Database db(path.string(), false);
    db.exec("UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  }
  try {
    RecordingReader newer(path.string());
    FAIL() << "a recording of a newer schema was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": schema version 99, this program reads 1 to 5");
  }
}

}  // namespace
}  // namespace myofem::clients
