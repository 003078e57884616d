#include "clients/dashboard/hub.hpp"

#include <chrono>
#include <cstdio>

#include "clients/dashboard/json_text.hpp"

namespace myofem::dashboard {
namespace {

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Wall-clock ns as ms with µs digits: exact in a JavaScript number (ns since the epoch is not).
void append_wall_ms(std::string& out, int64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(ns / 1'000'000),
                static_cast<long long>(ns % 1'000'000));
  out += buf;
}

// Appends `,"key":[v, ...]` of get(ring[k % ring.size()]) for k in [from, to): a message's column
// of the points a ring holds.
template <typename Point, typename Get>
void append_column(std::string& s, const char* key, const std::vector<Point>& ring, uint64_t from,
                   uint64_t to, Get get) {
  s += ",\"";
  s += key;
  s += "\":[";
  for (uint64_t k = from; k < to; ++k) {
    if (k != from) s += ',';
    append_json_number(s, get(ring[k % ring.size()]));
  }
  s += ']';
}

}  // namespace

Hub::Hub(size_t state_capacity) : capacity_(state_capacity == 0 ? 1 : state_capacity) {}

uint32_t Hub::add_muscle(const MuscleDescription& m) {
  std::lock_guard lock(mu_);
  for (size_t i = 0; i < feeds_.size(); ++i) {
    if (feeds_[i].desc.name != m.name) continue;
    if (feeds_[i].desc.daemon != m.daemon) {  // a restarted daemon: same muscle, new host
      feeds_[i].desc = m;
      ++muscles_version_;
    }
    return static_cast<uint32_t>(i);
  }
  Feed f;
  f.desc = m;
  f.ring.resize(capacity_);
  feeds_.push_back(std::move(f));
  ++muscles_version_;
  return static_cast<uint32_t>(feeds_.size() - 1);
}

void Hub::set_topology(uint32_t id, uint32_t mesh_version, std::string json,
                       std::vector<uint8_t> rest) {
  std::lock_guard lock(mu_);
  Feed& f = feeds_.at(id);
  f.topology_json = std::move(json);
  f.rest = std::move(rest);
  f.mesh_version = mesh_version;
  f.mesh.clear();  // a frame of the old topology must not follow the new one
  ++f.topology_version;
}

void Hub::set_mesh_frame(uint32_t id, uint32_t mesh_version, const std::vector<uint8_t>& frame) {
  std::lock_guard lock(mu_);
  Feed& f = feeds_.at(id);
  if (f.topology_version == 0 || mesh_version != f.mesh_version) return;  // no topology for it
  f.mesh.assign(frame.begin(), frame.end());
  ++f.mesh_count;
}

void Hub::push_state(uint32_t id, const StatePoint& s) {
  std::lock_guard lock(mu_);
  Feed& f = feeds_.at(id);
  f.ring[f.state_count % capacity_] = s;
  ++f.state_count;
}

void Hub::set_status(uint32_t id, std::string json) {
  std::lock_guard lock(mu_);
  Feed& f = feeds_.at(id);
  f.status_json = std::move(json);
  ++f.status_version;
}

uint32_t Hub::add_limb(const LimbDescription& l) {
  std::lock_guard lock(mu_);
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].desc.name != l.name) continue;
    if (joints_[i].desc.joint != l.joint || joints_[i].desc.muscles != l.muscles ||
        joints_[i].desc.axis != l.axis || joints_[i].desc.centre != l.centre) {
      joints_[i].desc = l;  // a restarted daemon hosting another limb of the name
      joints_[i].count = 0;
      ++limbs_version_;
    }
    return static_cast<uint32_t>(i);
  }
  JointFeed f;
  f.desc = l;
  f.ring.resize(capacity_);
  joints_.push_back(std::move(f));
  ++limbs_version_;
  return static_cast<uint32_t>(joints_.size() - 1);
}

void Hub::push_joint(uint32_t id, const JointPoint& p) {
  std::lock_guard lock(mu_);
  JointFeed& f = joints_.at(id);
  const size_t n = f.desc.muscles.size();
  if (p.torque_n_m.size() != n || p.moment_arm_m.size() != n) return;
  f.ring[f.count % capacity_] = p;
  ++f.count;
}

size_t Hub::muscle_count() const {
  std::lock_guard lock(mu_);
  return feeds_.size();
}

std::string Hub::muscles_json() const {
  std::string s = R"({"type":"muscles","muscles":[)";
  for (size_t i = 0; i < feeds_.size(); ++i) {
    const MuscleDescription& d = feeds_[i].desc;
    if (i) s += ',';
    s += R"({"id":)" + std::to_string(i) + R"(,"name":)";
    append_json_string(s, d.name);
    s += R"(,"daemon":)";
    append_json_string(s, d.daemon);
    s += R"(,"emg_stream":)";
    append_json_string(s, d.emg_stream);
    s += R"(,"tetrahedra":)" + std::to_string(d.tetrahedra);
    s += R"(,"surface_vertices":)" + std::to_string(d.surface_vertices);
    s += R"(,"surface_triangles":)" + std::to_string(d.surface_triangles);
    s += R"(,"step_s":)";
    append_json_number(s, d.step_s);
    s += R"(,"limb":)";
    append_json_string(s, d.limb);
    s += '}';
  }
  s += "]}";
  return s;
}

std::string Hub::limbs_json() const {
  std::string s = R"({"type":"limbs","limbs":[)";
  for (size_t i = 0; i < joints_.size(); ++i) {
    const LimbDescription& d = joints_[i].desc;
    if (i) s += ',';
    s += R"({"id":)" + std::to_string(i) + R"(,"name":)";
    append_json_string(s, d.name);
    s += R"(,"joint":)";
    append_json_string(s, d.joint);
    s += R"(,"muscles":[)";
    for (size_t k = 0; k < d.muscles.size(); ++k) {
      if (k) s += ',';
      append_json_string(s, d.muscles[k]);
    }
    for (const auto& [key, v] : {std::pair{"axis", &d.axis}, std::pair{"centre", &d.centre}}) {
      s += "],\"";
      s += key;
      s += "\":[";
      for (size_t i = 0; i < 3; ++i) {
        if (i) s += ',';
        append_json_number(s, (*v)[i]);
      }
    }
    s += "]}";
  }
  s += "]}";
  return s;
}

std::string Hub::joints_json(const JointFeed& f, uint32_t id, uint64_t from, uint64_t to) const {
  std::string s;
  s.reserve(64 + (to - from) * (60 + 40 * f.desc.muscles.size()));
  s += R"({"type":"joint","limb_id":)" + std::to_string(id);
  s += R"(,"first_seq":)" + std::to_string(f.ring[from % capacity_].seq);
  const auto column = [&](const char* key, auto get) {
    append_column(s, key, f.ring, from, to, get);
  };
  column("t", [](const JointPoint& p) { return p.sim_time_s; });
  column("angle", [](const JointPoint& p) { return p.angle_rad; });
  column("net", [](const JointPoint& p) { return p.net_torque_n_m; });
  column("cc", [](const JointPoint& p) { return p.co_contraction; });
  // Per muscle: one column each, in the limb's order.
  for (const char* key : {"torque", "arm"}) {
    s += ",\"";
    s += key;
    s += "\":[";
    for (size_t m = 0; m < f.desc.muscles.size(); ++m) {
      if (m) s += ',';
      s += '[';
      for (uint64_t k = from; k < to; ++k) {
        if (k != from) s += ',';
        const JointPoint& p = f.ring[k % capacity_];
        append_json_number(s, key[0] == 't' ? p.torque_n_m[m] : p.moment_arm_m[m]);
      }
      s += ']';
    }
    s += ']';
  }
  s += '}';
  return s;
}

bool Hub::next_joint(uint32_t id, Cursor& c, Message& out) {
  const JointFeed& f = joints_[id];
  uint64_t& sent = c.joint_count[id];
  if (f.count < sent) sent = 0;  // the limb was announced again: start over
  if (f.count == sent) return false;
  uint64_t from = sent;
  const uint64_t oldest = f.count > capacity_ ? f.count - capacity_ : 0;
  if (from < oldest) from = oldest;
  out.binary = false;
  out.text = joints_json(f, id, from, f.count);
  sent = f.count;
  return true;
}

std::string Hub::states_json(const Feed& f, uint32_t id, uint64_t from, uint64_t to) const {
  std::string s;
  s.reserve(64 + (to - from) * 80);
  s += R"({"type":"states","muscle_id":)" + std::to_string(id);
  s += R"(,"first_seq":)" + std::to_string(f.ring[from % capacity_].seq);
  const auto column = [&](const char* key, auto get) {
    append_column(s, key, f.ring, from, to, get);
  };
  column("t", [](const StatePoint& p) { return p.sim_time_s; });
  column("u", [](const StatePoint& p) { return p.excitation; });
  column("a", [](const StatePoint& p) { return p.activation; });
  column("f", [](const StatePoint& p) { return p.force_n; });
  column("eps", [](const StatePoint& p) { return p.ce_strain; });
  column("l", [](const StatePoint& p) { return p.mtu_length_m; });
  // The newest state's publication time and the moment the bridge sent it on, for the page's
  // delay figure (same machine, same wall clock).
  s += R"(,"published_ms":)";
  append_wall_ms(s, f.ring[(to - 1) % capacity_].published_ns);
  s += R"(,"sent_ms":)";
  append_wall_ms(s, wall_ns());
  s += '}';
  return s;
}

bool Hub::next_for(uint32_t id, Cursor& c, Message& out) {
  const Feed& f = feeds_[id];
  Cursor::PerMuscle& m = c.muscles[id];
  if (f.topology_version != m.topology_version) {
    out.binary = false;
    out.text = f.topology_json;
    m.topology_version = f.topology_version;
    m.rest_pending = true;
    // Frames of an older topology are not sent; the newest one of this, if any, is.
    m.mesh_count = f.mesh.empty() ? f.mesh_count : f.mesh_count - 1;
    return true;
  }
  if (m.rest_pending) {  // the positions follow their topology's JSON
    out.binary = true;
    out.bytes = f.rest;
    m.rest_pending = false;
    return true;
  }
  if (f.status_version != m.status_version && !f.status_json.empty()) {
    out.binary = false;
    out.text = f.status_json;
    m.status_version = f.status_version;
    return true;
  }
  if (f.state_count != m.state_count) {
    uint64_t from = m.state_count;
    const uint64_t oldest = f.state_count > capacity_ ? f.state_count - capacity_ : 0;
    if (from < oldest) {                                // fell behind the ring
      if (from > 0) c.states_skipped += oldest - from;  // 0: a new client, nothing missed
      from = oldest;
    }
    out.binary = false;
    out.text = states_json(f, id, from, f.state_count);
    m.state_count = f.state_count;
    return true;
  }
  if (f.mesh_count != m.mesh_count && !f.mesh.empty()) {
    if (f.mesh_count > m.mesh_count + 1) c.mesh_frames_skipped += f.mesh_count - m.mesh_count - 1;
    out.binary = true;
    out.bytes = f.mesh;
    m.mesh_count = f.mesh_count;
    return true;
  }
  return false;
}

bool Hub::next(Cursor& c, Message& out) {
  std::lock_guard lock(mu_);
  if (c.muscles_version != muscles_version_) {
    out.binary = false;
    out.text = muscles_json();
    c.muscles_version = muscles_version_;
    c.muscles.resize(feeds_.size());
    return true;
  }
  if (c.limbs_version != limbs_version_) {
    out.binary = false;
    out.text = limbs_json();
    c.limbs_version = limbs_version_;
    c.joint_count.resize(joints_.size());
    return true;
  }
  // Muscles and then limbs, in turn: ids below n are muscles', the rest limbs'.
  const size_t muscles = c.muscles.size(), n = muscles + c.joint_count.size();
  for (size_t k = 0; k < n; ++k) {
    const size_t id = (c.rotate + k) % n;
    const bool sent = id < muscles ? next_for(static_cast<uint32_t>(id), c, out)
                                   : next_joint(static_cast<uint32_t>(id - muscles), c, out);
    if (sent) {
      c.rotate = id + 1;
      return true;
    }
  }
  return false;
}

}  // namespace myofem::dashboard
