// The bridge's hub: what each browser is sent, in which order, and that a slow one gets the
// newest mesh frame and recent states instead of a backlog.

#include "clients/dashboard/hub.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "clients/dashboard/json_text.hpp"
#include "clients/dashboard/ws_server.hpp"

namespace myofem::dashboard {
namespace {

std::vector<uint8_t> frame(uint32_t id, uint32_t version, uint64_t seq) {
  std::vector<uint8_t> b(sizeof(MeshHeader) + 4 * 4);
  const MeshHeader h{kFrame, id, version, 1, seq, static_cast<int64_t>(seq) * 1000};
  std::memcpy(b.data(), &h, sizeof h);
  return b;
}

uint64_t frame_seq(const Message& m) {
  MeshHeader h;
  std::memcpy(&h, m.bytes.data(), sizeof h);
  return h.seq;
}

StatePoint state(uint64_t seq) {
  StatePoint p;
  p.seq = seq;
  p.sim_time_s = 0.002 * static_cast<double>(seq + 1);
  p.force_n = static_cast<double>(seq);
  p.published_ns = 1'700'000'000'123'456'789;
  return p;
}

// Counts the states of a "states" message by its "t" column.
size_t states_in(const std::string& json) {
  const size_t t = json.find("\"t\":[");
  const size_t end = json.find(']', t);
  if (t == std::string::npos || end == t + 5) return 0;
  size_t n = 1;
  for (size_t i = t; i < end; ++i) n += json[i] == ',';
  return n;
}

class HubTest : public ::testing::Test {
 protected:
  HubTest() : hub(100) {
    MuscleDescription d;
    d.name = "paper";
    d.daemon = "host:1";
    id = hub.add_muscle(d);
    hub.set_topology(id, 1, R"({"type":"topology"})", frame(id, 1, 0));
    hub.set_status(id, R"({"type":"status"})");
  }
  Hub hub;
  uint32_t id = 0;
  Hub::Cursor c;
  Message m;
};

TEST_F(HubTest, NewClientGetsListTopologyRestStatusInOrderThenNothing) {
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_FALSE(m.binary);
  EXPECT_NE(m.text.find(R"("type":"muscles")"), std::string::npos);
  EXPECT_NE(m.text.find(R"("name":"paper")"), std::string::npos);
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(m.text, R"({"type":"topology"})");
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_TRUE(m.binary);  // rest positions follow their topology
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(m.text, R"({"type":"status"})");
  EXPECT_FALSE(hub.next(c, m));
}

TEST_F(HubTest, ALimbsJointStatesComeAfterItsListInOneBatchWithAColumnPerMuscle) {
  while (hub.next(c, m)) {
  }
  const uint32_t limb =
      hub.add_limb({"arm", "elbow", {"biceps", "triceps"}, {1, 0, 0}, {0, 0.03, 0.2}});
  const double extensor[] = {0.0, -1.0, -2.0};  // N m
  for (uint64_t k = 0; k < 3; ++k) {
    JointPoint p;
    p.seq = k;
    p.sim_time_s = 0.005 * static_cast<double>(k + 1);
    p.net_torque_n_m = static_cast<double>(k);
    p.torque_n_m = {2.0 * static_cast<double>(k), extensor[k]};
    p.moment_arm_m = {0.03, -0.02};
    hub.push_joint(limb, p);
  }
  JointPoint wrong;  // one value for a limb of two muscles: dropped
  wrong.torque_n_m = {1.0};
  wrong.moment_arm_m = {0.01};
  hub.push_joint(limb, wrong);
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(m.text,
            R"({"type":"limbs","limbs":[{"id":0,"name":"arm","joint":"elbow","muscles":["biceps",)"
            R"("triceps"],"axis":[1,0,0],"centre":[0,0.03,0.2]}]})");
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(m.text,
            R"({"type":"joint","limb_id":0,"first_seq":0,"t":[0.005,0.01,0.015],"angle":[0,0,0],)"
            R"("net":[0,1,2],"cc":[0,0,0],"torque":[[0,2,4],[0,-1,-2]],)"
            R"("arm":[[0.03,0.03,0.03],[-0.02,-0.02,-0.02]]})");
  EXPECT_FALSE(hub.next(c, m));
  // The same limb hosting other muscles (a restarted daemon) is announced again.
  EXPECT_EQ(hub.add_limb({"arm", "elbow", {"biceps"}, {1, 0, 0}, {0, 0.03, 0.2}}), limb);
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_NE(m.text.find(R"("muscles":["biceps"])"), std::string::npos);
  EXPECT_FALSE(hub.next(c, m));
}

TEST_F(HubTest, SlowClientGetsOnlyTheNewestMeshFrame) {
  while (hub.next(c, m)) {
  }
  for (uint64_t s = 1; s <= 50; ++s) hub.set_mesh_frame(id, 1, frame(id, 1, s));
  ASSERT_TRUE(hub.next(c, m));
  ASSERT_TRUE(m.binary);
  EXPECT_EQ(frame_seq(m), 50u);
  EXPECT_EQ(c.mesh_frames_skipped, 49u);
  EXPECT_FALSE(hub.next(c, m));
  hub.set_mesh_frame(id, 1, frame(id, 1, 51));
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(frame_seq(m), 51u);
}

TEST_F(HubTest, FramesOfAnotherTopologyAreNotSent) {
  while (hub.next(c, m)) {
  }
  hub.set_mesh_frame(id, 2, frame(id, 2, 1));  // version 2 before its topology
  EXPECT_FALSE(hub.next(c, m));
  hub.set_mesh_frame(id, 1, frame(id, 1, 2));
  hub.set_topology(id, 2, R"({"type":"topology","v":2})", frame(id, 2, 0));
  ASSERT_TRUE(hub.next(c, m));  // the new topology first; the old version's frame is gone
  EXPECT_EQ(m.text, R"({"type":"topology","v":2})");
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_TRUE(m.binary);
  EXPECT_FALSE(hub.next(c, m));
}

TEST_F(HubTest, StatesComeInOneBatchSinceTheCursor) {
  while (hub.next(c, m)) {
  }
  for (uint64_t s = 0; s < 30; ++s) hub.push_state(id, state(s));
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(states_in(m.text), 30u);
  EXPECT_NE(m.text.find(R"("first_seq":0)"), std::string::npos);
  EXPECT_NE(m.text.find(R"("published_ms":1700000000123.456789)"), std::string::npos);
  for (uint64_t s = 30; s < 35; ++s) hub.push_state(id, state(s));
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(states_in(m.text), 5u);
  EXPECT_NE(m.text.find(R"("first_seq":30)"), std::string::npos);
  EXPECT_EQ(c.states_skipped, 0u);
}

TEST_F(HubTest, ClientBehindTheRingSkipsToItsOldestState) {
  while (hub.next(c, m)) {
  }
  hub.push_state(id, state(0));
  ASSERT_TRUE(hub.next(c, m));
  for (uint64_t s = 1; s <= 250; ++s) hub.push_state(id, state(s));  // ring of 100
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_EQ(states_in(m.text), 100u);
  EXPECT_NE(m.text.find(R"("first_seq":151)"), std::string::npos);
  EXPECT_EQ(c.states_skipped, 150u);
}

TEST_F(HubTest, MusclesAreServedInTurn) {
  MuscleDescription d;
  d.name = "second";
  const uint32_t id2 = hub.add_muscle(d);
  EXPECT_EQ(id2, 1u);
  EXPECT_EQ(hub.add_muscle(d), 1u);  // same name, same id
  while (hub.next(c, m)) {
  }
  for (int k = 0; k < 3; ++k) {
    hub.push_state(id, state(static_cast<uint64_t>(k)));
    hub.push_state(id2, state(static_cast<uint64_t>(k)));
  }
  ASSERT_TRUE(hub.next(c, m));
  const bool first_is_0 = m.text.find(R"("muscle_id":0)") != std::string::npos;
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_NE(m.text.find(first_is_0 ? R"("muscle_id":1)" : R"("muscle_id":0)"), std::string::npos);
}

TEST_F(HubTest, RestartedDaemonIsAnnouncedAgain) {
  while (hub.next(c, m)) {
  }
  MuscleDescription d;
  d.name = "paper";
  d.daemon = "host:2";
  EXPECT_EQ(hub.add_muscle(d), id);
  ASSERT_TRUE(hub.next(c, m));
  EXPECT_NE(m.text.find(R"("daemon":"host:2")"), std::string::npos);
}

TEST(JsonText, EscapesStringsAndNullsNonFiniteNumbers) {
  std::string s;
  append_json_string(s, "a\"b\\c\nd\x01");
  EXPECT_EQ(s, R"("a\"b\\c\nd\u0001")");
  s.clear();
  append_json_number(s, 0.1);
  s += ',';
  append_json_number(s, 1.23456789012);  // 9 significant digits
  s += ',';
  append_json_number(s, std::numeric_limits<double>::quiet_NaN());
  s += ',';
  append_json_number(s, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(s, "0.1,1.23456789,null,null");
}

TEST(WsServer, TokenIsNeededOffLoopbackOnly) {
  EXPECT_FALSE(needs_token("127.0.0.1"));
  EXPECT_FALSE(needs_token("127.1.2.3"));
  EXPECT_FALSE(needs_token("::1"));
  EXPECT_FALSE(needs_token("localhost"));
  EXPECT_TRUE(needs_token("0.0.0.0"));
  EXPECT_TRUE(needs_token("192.168.1.10"));
  EXPECT_TRUE(needs_token("::"));
}

TEST(WsServer, LoopbackHostsAreTheOnesWithoutAToken) {
  EXPECT_TRUE(host_is_loopback("127.0.0.1:8080"));
  EXPECT_TRUE(host_is_loopback("localhost:8080"));
  EXPECT_TRUE(host_is_loopback("localhost"));
  EXPECT_TRUE(host_is_loopback("[::1]:8080"));
  EXPECT_FALSE(host_is_loopback("evil.example:8080"));  // DNS rebinding to 127.0.0.1
  EXPECT_FALSE(host_is_loopback("127.0.0.1.evil.example:8080"));
  EXPECT_FALSE(host_is_loopback("192.168.1.10:8080"));
  EXPECT_FALSE(host_is_loopback(""));
  EXPECT_FALSE(host_is_loopback("[::]:8080"));
}

}  // namespace
}  // namespace myofem::dashboard
