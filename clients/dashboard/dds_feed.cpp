#include "clients/dashboard/dds_feed.hpp"

#include <cstdio>
#include <cstring>

#include "clients/common/client_options.hpp"
#include "clients/dashboard/json_text.hpp"

namespace myofem::dashboard {
namespace {

void append_key(std::string& s, const char* key) {
  s += ",\"";
  s += key;
  s += "\":";
}
void append_u64(std::string& s, const char* key, uint64_t v) {
  append_key(s, key);
  s += std::to_string(v);
}
void append_double(std::string& s, const char* key, double v) {
  append_key(s, key);
  append_json_number(s, v);
}

std::string status_json(uint32_t id, const msgs::ServerStatus& st) {
  std::string s = R"({"type":"status","muscle_id":)" + std::to_string(id);
  append_key(s, "state");
  append_json_string(s, msgs::run_state_name(st.state));
  append_double(s, "real_time_factor", st.real_time_factor);
  append_u64(s, "steps", st.steps);
  append_u64(s, "deadline_misses", st.deadline_misses);
  append_u64(s, "frames_accepted", st.frames_accepted);
  append_u64(s, "rejected", msgs::rejected_total(st.rejected));
  append_u64(s, "gaps_filled", st.gaps_filled);
  append_u64(s, "stream_restarts", st.stream_restarts);
  append_u64(s, "frames_lost", st.frames_lost);
  append_u64(s, "simulation_resets", st.simulation_resets);
  append_u64(s, "late_refreshes", st.late_refreshes);
  append_u64(s, "refresh_waits", st.refresh_waits);
  append_key(s, "deterministic");
  s += st.deterministic ? "true" : "false";
  append_u64(s, "motion_frames_accepted", st.motion_frames_accepted);
  append_u64(s, "motion_holds", st.motion_holds);
  append_key(s, "motion_stale");
  s += st.motion_stale ? "true" : "false";
  append_double(s, "step_compute_us_max", st.step_compute_us_max);
  append_double(s, "mvc", st.mvc);
  append_key(s, "last_error");
  append_json_string(s, st.last_error ? st.last_error : "");
  s += '}';
  return s;
}

template <typename Seq>
void put_floats(std::vector<uint8_t>& out, const Seq& seq) {
  const size_t at = out.size();
  out.resize(at + seq._length * sizeof(float));
  if (seq._length) std::memcpy(out.data() + at, seq._buffer, seq._length * sizeof(float));
}

void put_header(std::vector<uint8_t>& out, const MeshHeader& h) {
  out.resize(sizeof h);
  std::memcpy(out.data(), &h, sizeof h);  // x86-64 and the browser are both little-endian
}

}  // namespace

struct DdsFeed::Watched {
  Watched(const msgs::Participant& p, const std::string& name)
      : states(p, msgs::state_topic(name), msgs::QosProfile::kState),
        mesh(p, msgs::mesh_topic(name), msgs::QosProfile::kMesh),
        topology(p, msgs::topology_topic(name), msgs::QosProfile::kLatched),
        status(p, msgs::status_topic(name), msgs::QosProfile::kLatched) {}
  uint32_t id = 0;
  uint32_t mesh_version = 0, vertices = 0;
  bool have_topology = false;
  msgs::Reader<msgs::MuscleState> states;
  msgs::Reader<msgs::SurfaceFrame> mesh;
  msgs::Reader<msgs::SurfaceTopology> topology;
  msgs::Reader<msgs::ServerStatus> status;
};

struct DdsFeed::WatchedLimb {
  WatchedLimb(const msgs::Participant& p, const std::string& name)
      : joint(p, msgs::joint_topic(name), msgs::QosProfile::kState) {}
  std::string name;
  msgs::Reader<msgs::JointState> joint;
};

DdsFeed::DdsFeed(const msgs::DomainSettings& domain, Hub& hub, std::function<void()> notify,
                 int64_t coalesce_ns)
    : participant_(clients::resolve_domain(domain)),
      waitset_(participant_),
      info_(participant_, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany),
      hub_(hub),
      notify_(std::move(notify)),
      coalesce_ns_(coalesce_ns) {
  waitset_.attach(info_.get());
}

DdsFeed::~DdsFeed() = default;

void DdsFeed::wake() { waitset_.wake(); }

void DdsFeed::follow(const msgs::HostedMuscle& h, const std::string& daemon) {
  MuscleDescription d;
  d.name = h.name ? h.name : "";
  d.daemon = daemon;
  d.emg_stream = h.emg_stream ? h.emg_stream : "";
  d.tetrahedra = h.tetrahedra;
  d.surface_vertices = h.surface_vertices;
  d.surface_triangles = h.surface_triangles;
  d.step_s = h.step_s;
  d.limb = h.limb ? h.limb : "";
  if (!msgs::valid_name(d.name)) return;  // not a topic we could subscribe to
  if (msgs::valid_name(d.limb) && !limbs_.count(d.limb)) {
    auto l = std::make_unique<WatchedLimb>(participant_, d.limb);
    l->name = d.limb;
    waitset_.attach(l->joint.get());
    limbs_[d.limb] = std::move(l);
  }
  const uint32_t id = hub_.add_muscle(d);
  auto& w = muscles_[d.name];
  if (w) return;
  w = std::make_unique<Watched>(participant_, d.name);
  w->id = id;
  waitset_.attach(w->states.get());
  waitset_.attach(w->mesh.get());
  waitset_.attach(w->topology.get());
  waitset_.attach(w->status.get());
}

bool DdsFeed::take_all() {
  bool any = false;
  info_.take([&](const msgs::MuscleInfo& m, const dds_sample_info_t&) {
    for (uint32_t i = 0; i < m.muscles._length; ++i)
      follow(m.muscles._buffer[i], m.daemon ? m.daemon : "");
    any = true;
  });
  for (auto& [name, l] : limbs_) {
    while (l->joint.take([&](const msgs::JointState& j, const dds_sample_info_t&) {
      LimbDescription d{name, j.joint ? j.joint : "", {}, {}, {}};
      for (int i = 0; i < 3; ++i) {
        d.axis[i] = j.axis[i];
        d.centre[i] = j.centre[i];
      }
      JointPoint p;
      p.seq = j.seq;
      p.sim_time_s = static_cast<double>(j.sim_time_ns) * 1e-9;
      p.angle_rad = j.angle_rad;
      p.net_torque_n_m = j.net_torque_n_m;
      p.co_contraction = j.co_contraction;
      for (uint32_t k = 0; k < j.muscles._length; ++k) {
        const msgs::JointMuscle& m = j.muscles._buffer[k];
        d.muscles.emplace_back(m.name ? m.name : "");
        p.torque_n_m.push_back(m.torque_n_m);
        p.moment_arm_m.push_back(m.moment_arm_m);
      }
      hub_.push_joint(hub_.add_limb(d), p);
      any = true;
    }) > 0) {
    }
  }
  for (auto& [name, w] : muscles_) {
    Watched& x = *w;
    x.topology.take([&](const msgs::SurfaceTopology& t, const dds_sample_info_t&) {
      const uint32_t n = t.rest_positions._length / 3;
      bool ok = t.rest_positions._length % 3 == 0 && t.triangles._length % 3 == 0 &&
                t.triangle_region._length == t.triangles._length / 3;
      for (uint32_t k = 0; ok && k < t.triangles._length; ++k) ok = t.triangles._buffer[k] < n;
      for (uint32_t k = 0; ok && k < t.triangle_region._length; ++k)
        ok = t.triangle_region._buffer[k] < t.region_names._length;
      if (!ok) {
        ++dropped_;
        return;
      }
      std::string s = R"({"type":"topology","muscle_id":)" + std::to_string(x.id);
      append_u64(s, "mesh_version", t.mesh_version);
      append_u64(s, "vertices", n);
      s += R"(,"triangles":[)";
      for (uint32_t k = 0; k < t.triangles._length; ++k) {
        if (k) s += ',';
        s += std::to_string(t.triangles._buffer[k]);
      }
      s += R"(],"triangle_region":[)";
      for (uint32_t k = 0; k < t.triangle_region._length; ++k) {
        if (k) s += ',';
        s += std::to_string(t.triangle_region._buffer[k]);
      }
      s += R"(],"region_names":[)";
      for (uint32_t k = 0; k < t.region_names._length; ++k) {
        if (k) s += ',';
        append_json_string(s, t.region_names._buffer[k] ? t.region_names._buffer[k] : "");
      }
      s += "]}";
      std::vector<uint8_t> rest;
      put_header(rest, MeshHeader{kRestPositions, x.id, t.mesh_version, n, 0, 0});
      put_floats(rest, t.rest_positions);
      hub_.set_topology(x.id, t.mesh_version, std::move(s), std::move(rest));
      x.mesh_version = t.mesh_version;
      x.vertices = n;
      x.have_topology = true;
      any = true;
    });
    x.status.take([&](const msgs::ServerStatus& st, const dds_sample_info_t&) {
      hub_.set_status(x.id, status_json(x.id, st));
      any = true;
    });
    while (x.states.take([&](const msgs::MuscleState& s, const dds_sample_info_t& info) {
      StatePoint p;
      p.seq = s.seq;
      p.sim_time_s = static_cast<double>(s.sim_time_ns) * 1e-9;
      p.excitation = s.excitation;
      p.activation = s.activation;
      p.force_n = s.force_n;
      p.ce_strain = s.ce_strain_mean;
      p.mtu_length_m = s.mtu_length_m;
      p.published_ns = info.source_timestamp;
      hub_.push_state(x.id, p);
      any = true;
    }) > 0) {
    }
    // Mesh: only the newest of what arrived is worth building.
    bool built = false;
    x.mesh.take(
        [&](const msgs::SurfaceFrame& f, const dds_sample_info_t&) {
          if (!x.have_topology || f.mesh_version != x.mesh_version ||
              f.positions._length != 3 * x.vertices || f.strain._length != x.vertices) {
            ++dropped_;
            return;
          }
          built = true;
          // Loans are valid during take(): build here, at most a handful of frames per call.
          put_header(scratch_,
                     MeshHeader{kFrame, x.id, f.mesh_version, x.vertices, f.seq, f.sim_time_ns});
          put_floats(scratch_, f.positions);
          put_floats(scratch_, f.strain);
        },
        8);
    if (built) {
      hub_.set_mesh_frame(x.id, x.mesh_version, scratch_);
      any = true;
    }
  }
  return any;
}

void DdsFeed::run(const std::atomic<bool>& stop) {
  int64_t last_notify = 0;
  while (!stop.load()) {
    waitset_.wait(100'000'000);
    if (stop.load()) break;
    if (!take_all()) continue;
    // Coalesce: a state every 2 ms need not wake the WebSocket loop every 2 ms.
    // After a wait, take what arrived meanwhile so the browser gets it in the same wake-up.
    if (clients::monotonic_ns() - last_notify < coalesce_ns_) {
      clients::sleep_until_ns(last_notify + coalesce_ns_);
      take_all();
    }
    notify_();
    last_notify = clients::monotonic_ns();
  }
}

}  // namespace myofem::dashboard
