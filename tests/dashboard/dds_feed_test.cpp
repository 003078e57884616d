// The bridge's DDS side against real DDS on loopback: what it forwards to the hub, and that
// inconsistent samples (a triangle past the vertices, a frame of the wrong size, a frame of an
// unknown topology) are dropped and counted while the rest goes on.

#include "clients/dashboard/dds_feed.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

namespace myofem::dashboard {
namespace {

using namespace std::chrono_literals;

// One DDS domain per fixture: ctest runs tests in parallel, each in its own process.
msgs::DomainSettings test_domain(uint32_t id) {
  return {id, MYOFEM_SOURCE_DIR "/config/cyclonedds-loopback.xml"};
}

template <typename F>
bool eventually(F done, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

class DdsFeedTest : public ::testing::Test {
 protected:
  explicit DdsFeedTest(uint32_t domain = 71)
      : feed(
            test_domain(domain), hub, [this] { ++notified; }, 1'000'000),
        p(test_domain(domain)),
        info(p, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany),
        topology(p, msgs::topology_topic("alpha"), msgs::QosProfile::kLatched),
        mesh(p, msgs::mesh_topic("alpha"), msgs::QosProfile::kMesh),
        states(p, msgs::state_topic("alpha"), msgs::QosProfile::kState),
        status(p, msgs::status_topic("alpha"), msgs::QosProfile::kLatched) {
    thread = std::thread([this] { feed.run(stop); });
  }
  ~DdsFeedTest() override {
    stop = true;
    feed.wake();
    thread.join();
  }

  // Everything the hub has for a browser now, drained.
  std::vector<Message> drain() {
    std::vector<Message> out;
    Message m;
    while (hub.next(cursor, m)) out.push_back(m);
    return out;
  }

  // Publishes a MuscleInfo_ of `daemon` listing `names` (each on stream emg0, 4 vertices); the
  // default lists one name that is not a valid topic name, which must not be followed.
  void announce(const char* daemon = "test:1",
                std::vector<const char*> names = {"alpha", "not a/topic"}) {
    std::vector<msgs::HostedMuscle> listed(names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      listed[i].name = const_cast<char*>(names[i]);
      listed[i].emg_stream = const_cast<char*>("emg0");
      listed[i].surface_vertices = 4;
    }
    msgs::MuscleInfo m{};
    m.daemon = const_cast<char*>(daemon);
    m.version = const_cast<char*>("test");
    msgs::borrow(m.muscles, listed.data(), listed.size());
    ASSERT_TRUE(info.write(m));
  }

  // A tetrahedron's surface: 4 vertices, 4 triangles; `bad` points one index past them.
  void publish_topology(uint32_t version, bool bad) {
    float rest[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    uint32_t tris[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, bad ? 4u : 3u};
    uint8_t region[4] = {0, 0, 0, 0};
    char* names[1] = {const_cast<char*>("muscle")};
    msgs::SurfaceTopology t{};
    t.mesh_version = version;
    msgs::borrow(t.rest_positions, rest, 12);
    msgs::borrow(t.triangles, tris, 12);
    msgs::borrow(t.triangle_region, region, 4);
    msgs::borrow(t.region_names, names, 1);
    ASSERT_TRUE(topology.write(t));
  }

  void publish_frame(uint32_t version, uint64_t seq, size_t vertices) {
    std::vector<float> pos(3 * vertices, 0.5f), strain(vertices, -0.01f);
    msgs::SurfaceFrame f{};
    f.mesh_version = version;
    f.seq = seq;
    f.sim_time_ns = static_cast<int64_t>(seq) * 16'000'000;
    msgs::borrow(f.positions, pos.data(), pos.size());
    msgs::borrow(f.strain, strain.data(), strain.size());
    ASSERT_TRUE(mesh.write(f));
  }

  Hub hub;
  std::atomic<int> notified{0};
  DdsFeed feed;
  std::atomic<bool> stop{false};
  std::thread thread;
  msgs::Participant p;
  msgs::Writer<msgs::MuscleInfo> info;
  msgs::Writer<msgs::SurfaceTopology> topology;
  msgs::Writer<msgs::SurfaceFrame> mesh;
  msgs::Writer<msgs::MuscleState> states;
  msgs::Writer<msgs::ServerStatus> status;
  Hub::Cursor cursor;
};

// The "f" columns of every states message, in order (a slow feed may batch them differently).
std::string forces(const std::vector<Message>& ms) {
  std::string all;
  for (const Message& m : ms) {
    const size_t at = m.text.find(R"("f":[)");
    if (m.binary || at == std::string::npos) continue;
    const size_t end = m.text.find(']', at);
    if (!all.empty()) all += ',';
    all += m.text.substr(at + 5, end - at - 5);
  }
  return all;
}

bool has_text(const std::vector<Message>& ms, const std::string& needle) {
  for (const Message& m : ms)
    if (!m.binary && m.text.find(needle) != std::string::npos) return true;
  return false;
}

int binary_kind(const std::vector<Message>& ms, uint32_t kind) {
  int n = 0;
  for (const Message& m : ms) {
    if (!m.binary || m.bytes.size() < sizeof(MeshHeader)) continue;
    MeshHeader h;
    std::memcpy(&h, m.bytes.data(), sizeof h);
    n += h.kind == kind;
  }
  return n;
}

TEST_F(DdsFeedTest, ForwardsAGoodMuscleAndDropsInconsistentSamples) {
  announce();
  ASSERT_TRUE(eventually([&] { return hub.muscle_count() == 1; }));
  ASSERT_TRUE(
      eventually([&] { return states.matched_readers() > 0 && mesh.matched_readers() > 0; }));
  auto first = drain();
  EXPECT_TRUE(has_text(first, R"("name":"alpha")"));
  EXPECT_FALSE(has_text(first, "not a/topic"));

  publish_topology(1, /*bad=*/true);
  ASSERT_TRUE(eventually([&] { return feed.dropped() == 1; }));
  publish_frame(1, 1, 4);  // no topology of version 1 accepted yet
  ASSERT_TRUE(eventually([&] { return feed.dropped() == 2; }));
  EXPECT_TRUE(drain().empty());

  publish_topology(1, /*bad=*/false);
  std::vector<Message> got;
  ASSERT_TRUE(eventually([&] {
    for (Message& m : drain()) got.push_back(m);
    return binary_kind(got, kRestPositions) == 1;
  }));
  EXPECT_TRUE(has_text(got, R"("triangles":[0,2,1,0,1,3,0,3,2,1,2,3])"));
  EXPECT_TRUE(has_text(got, R"("region_names":["muscle"])"));

  publish_frame(1, 2, 5);  // one vertex too many
  ASSERT_TRUE(eventually([&] { return feed.dropped() == 3; }));
  publish_frame(2, 3, 4);  // a topology version that never came
  ASSERT_TRUE(eventually([&] { return feed.dropped() == 4; }));
  publish_frame(1, 4, 4);
  got.clear();
  ASSERT_TRUE(eventually([&] {
    for (Message& m : drain()) got.push_back(m);
    return binary_kind(got, kFrame) == 1;
  }));
  for (const Message& m : got) {
    if (!m.binary) continue;
    MeshHeader h;
    std::memcpy(&h, m.bytes.data(), sizeof h);
    EXPECT_EQ(h.seq, 4u);
    EXPECT_EQ(m.bytes.size(), sizeof(MeshHeader) + 4 * 4 * 4);  // xyz + strain per vertex
  }

  for (uint64_t k = 0; k < 10; ++k) {
    msgs::MuscleState s{};
    s.seq = k;
    s.sim_time_ns = static_cast<int64_t>(k + 1) * 2'000'000;
    s.force_n = 10.0 * static_cast<double>(k);
    ASSERT_TRUE(states.write(s, 1'700'000'000'000'000'000 + static_cast<int64_t>(k)));
  }
  msgs::ServerStatus st{};
  st.muscle = const_cast<char*>("alpha");
  st.state = myofem_msg_dds__EMG_STALE;
  st.last_error = const_cast<char*>("said \"no\"");
  ASSERT_TRUE(status.write(st));
  got.clear();
  ASSERT_TRUE(eventually([&] {
    for (Message& m : drain()) got.push_back(m);
    return forces(got) == "0,10,20,30,40,50,60,70,80,90" && has_text(got, R"("state":"emg-stale")");
  }));
  EXPECT_TRUE(has_text(got, R"("published_ms":1700000000000.000009)"));
  EXPECT_TRUE(has_text(got, R"("last_error":"said \"no\"")"));
  EXPECT_EQ(feed.dropped(), 4u);
  EXPECT_GT(notified.load(), 0);
}

class DdsFeedTwoDaemonsTest : public DdsFeedTest {
 protected:
  DdsFeedTwoDaemonsTest() : DdsFeedTest(72) {}
};

TEST_F(DdsFeedTwoDaemonsTest, MusclesOfASecondDaemonAppearToo) {
  announce();
  ASSERT_TRUE(eventually([&] { return hub.muscle_count() == 1; }));
  announce("test:2", {"beta"});
  ASSERT_TRUE(eventually([&] { return hub.muscle_count() == 2; }));
  std::vector<Message> got = drain();
  ASSERT_FALSE(got.empty());
  EXPECT_NE(got.front().text.find(R"("name":"alpha")"), std::string::npos);
  EXPECT_NE(got.front().text.find(R"("name":"beta","daemon":"test:2")"), std::string::npos);
}

}  // namespace
}  // namespace myofem::dashboard
