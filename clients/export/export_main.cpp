// myofem-export: a myofem recording (SQLite, from myofem-record) to one CSV per topic, to
// OpenSim storage files (.sto) of activation and tendon force against time, one per muscle, and
// of a limb's joint moment (inverse dynamics' layout), and to a ParaView series (.pvd of .vtu)
// of each muscle's recorded deforming surface.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "clients/common/recording_reader.hpp"
#include "clients/common/sqlite_db.hpp"
#include "common/build_info.hpp"
#include "formats/vtk_writer.hpp"

namespace myofem::clients {
namespace {

namespace fs = std::filesystem;

// rt/myofem/paper/state -> paper_state
std::string file_stem(const std::string& topic) {
  std::string s = topic.rfind("rt/myofem/", 0) == 0 ? topic.substr(10) : topic;
  for (char& c : s)
    if (c == '/') c = '_';
  return s;
}

std::ofstream open_out(const fs::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error(p.string() + ": cannot write");
  f.precision(17);
  return f;
}

// Every scalar column of `table` for `topic_id`, in time order, as CSV.
size_t export_scalars(Database& db, const std::string& table, const std::string& order,
                      int topic_id, const fs::path& out) {
  Statement cols(db, "SELECT name, type FROM pragma_table_info('" + table + "')");
  std::vector<std::string> names;
  while (cols.next())
    if (cols.text(1) != "BLOB" && cols.text(0) != "topic_id") names.push_back(cols.text(0));
  std::string select;
  for (const auto& n : names) select += (select.empty() ? "" : ", ") + n;
  Statement q(db, "SELECT " + select + " FROM " + table + " WHERE topic_id = ? ORDER BY " + order);
  q.bind(1, int64_t{topic_id});
  std::ofstream f = open_out(out);
  for (size_t i = 0; i < names.size(); ++i) f << (i ? "," : "") << names[i];
  f << "\n";
  size_t rows = 0;
  while (q.next()) {
    for (size_t i = 0; i < names.size(); ++i) {
      if (i) f << ",";
      const int col = static_cast<int>(i);
      if (q.is_null(col)) continue;
      if (q.type(col) == SQLITE_FLOAT) {
        f << q.real(col);  // 17 significant digits: the double round-trips
        continue;
      }
      if (q.type(col) == SQLITE_INTEGER) {
        f << q.integer(col);
        continue;
      }
      const std::string v = q.text(col);
      const bool quote = v.find_first_of(",\"\n") != std::string::npos;
      if (quote) {
        f << '"';
        for (char c : v) f << (c == '"' ? "\"\"" : std::string(1, c));
        f << '"';
      } else {
        f << v;
      }
    }
    f << "\n";
    ++rows;
  }
  return rows;
}

// EMG frames as samples: time_s (source clock), then one column per channel (V).
size_t export_emg(RecordingReader& recording, int topic_id, const fs::path& out) {
  const std::vector<std::string> names = recording.channel_labels(topic_id);
  std::ofstream f = open_out(out);
  bool header = false;
  size_t rows = 0;
  recording.emg_frames(topic_id, [&](const recorded::EmgFrame& frame) {
    const int nc = static_cast<int>(frame.channel_count);
    if (!header) {
      f << "time_s";
      for (int c = 0; c < nc; ++c)
        f << "," << (c < static_cast<int>(names.size()) ? names[c] : "ch" + std::to_string(c));
      f << "\n";
      header = true;
    }
    const size_t n = frame.samples.size() / static_cast<size_t>(nc);
    for (size_t i = 0; i < n; ++i) {
      f << static_cast<double>(frame.t0_ns) * 1e-9 + static_cast<double>(i) / frame.sample_rate_hz;
      for (int c = 0; c < nc; ++c) f << "," << frame.samples[i * nc + c];
      f << "\n";
      ++rows;
    }
    return true;
  });
  return rows;
}

// Motion frames as samples: time_s (source clock), value (m or rad, as the motion's topic).
size_t export_motion(RecordingReader& recording, int topic_id, const fs::path& out) {
  std::ofstream f = open_out(out);
  f << "time_s,value\n";
  size_t rows = 0;
  recording.motion_frames(topic_id, [&](const recorded::MotionFrame& m) {
    for (size_t i = 0; i < m.values.size(); ++i, ++rows)
      f << static_cast<double>(m.t0_ns) * 1e-9 + static_cast<double>(i) / m.sample_rate_hz << ","
        << m.values[i] << "\n";
    return true;
  });
  return rows;
}

// The surface frames of rt/myofem/<muscle>/mesh as a ParaView series: <muscle>_surface.pvd and
// its <muscle>_surface/surface_NNNNN.vtu, each the muscle's deformed surface (positions as
// published, float32 m) with the triangles and regions of its topology of the same
// mesh_version, and the contractile strain per vertex. Returns the frames written.
size_t export_surfaces(RecordingReader& recording, int topic_id, const std::string& muscle,
                       const fs::path& out_dir) {
  // The topology of each mesh version, as last received.
  struct Topology {
    Surface surface;
    size_t vertices = 0;
  };
  std::map<int64_t, Topology> topologies;
  const std::string topology_topic = "rt/myofem/" + muscle + "/mesh_topology";
  for (const recorded::SurfaceTopology& r : recording.surface_topologies(topology_topic)) {
    Topology& t = topologies[r.mesh_version];
    t = Topology{};
    t.vertices = r.rest_positions.size() / 3;
    const std::vector<uint32_t>& tri = r.triangles;
    for (size_t k = 0; k + 2 < tri.size(); k += 3) {
      for (int i = 0; i < 3; ++i)
        if (tri[k + i] >= t.vertices)
          throw std::runtime_error(topology_topic + ": triangle " + std::to_string(k / 3) +
                                   " names vertex " + std::to_string(tri[k + i]) + " of " +
                                   std::to_string(t.vertices));
      t.surface.triangles.push_back(
          {static_cast<int>(tri[k]), static_cast<int>(tri[k + 1]), static_cast<int>(tri[k + 2])});
      t.surface.region_of_triangle.push_back(
          static_cast<Region>(k / 3 < r.triangle_region.size() ? r.triangle_region[k / 3] : 0));
    }
    t.surface.node_of_vertex.resize(t.vertices);
    for (size_t v = 0; v < t.vertices; ++v) t.surface.node_of_vertex[v] = static_cast<int>(v);
  }
  const std::string folder = muscle + "_surface";
  fs::create_directories(out_dir / folder);
  io::PvdSeries series((out_dir / (folder + ".pvd")).string());
  size_t frames = 0, without_topology = 0;
  Eigen::Matrix3Xd x;
  std::vector<double> strain;
  recording.surface_frames(topic_id, [&](const recorded::SurfaceFrame& frame) {
    const auto t = topologies.find(frame.mesh_version);
    if (t == topologies.end() || frame.positions.size() != t->second.vertices * 3) {
      ++without_topology;  // recorded before its topology, or of another mesh version
      return true;
    }
    const size_t nv = t->second.vertices;
    x.resize(3, static_cast<Eigen::Index>(nv));
    for (size_t v = 0; v < nv; ++v)
      for (int i = 0; i < 3; ++i) x(i, static_cast<Eigen::Index>(v)) = frame.positions[3 * v + i];
    strain.assign(frame.strain.begin(), frame.strain.end());
    char name[40];
    std::snprintf(name, sizeof name, "surface_%05zu.vtu", frames++);
    io::write_vtu_surface((out_dir / folder / name).string(), t->second.surface, x, "strain",
                          strain);
    series.add(static_cast<double>(frame.sim_time_ns) * 1e-9, folder + "/" + name);
    return true;
  });
  if (without_topology > 0)
    std::fprintf(stderr,
                 "myofem-export: %zu surface frames of %s had no recorded topology of their mesh "
                 "version: left out\n",
                 without_topology, muscle.c_str());
  return frames;
}

// OpenSim storage (version 1): time, <muscle>_activation, <muscle>_force.
size_t export_sto(RecordingReader& recording, int topic_id, const std::string& muscle,
                  const fs::path& out) {
  const std::vector<recorded::StateSample> states = recording.states(topic_id);
  std::ofstream f = open_out(out);
  f << muscle << " activation and tendon force (myofem)\nversion=1\nnRows=" << states.size()
    << "\nnColumns=3\ninDegrees=no\nendheader\ntime\t" << muscle << "_activation\t" << muscle
    << "_force\n";
  for (const recorded::StateSample& s : states)
    f << static_cast<double>(s.sim_time_ns) * 1e-9 << "\t" << s.activation << "\t" << s.force_n
      << "\n";
  return states.size();
}

// OpenSim's inverse-dynamics layout, as `myofemd simulate` writes joint.sto: time and
// <joint>_moment (the muscles' net torque, N m).
size_t export_joint_sto(RecordingReader& recording, int topic_id, const std::string& limb,
                        const fs::path& out) {
  const std::vector<recorded::JointMoment> moments = recording.joint_moments(topic_id);
  const std::string joint = moments.empty() ? "joint" : moments.front().joint;
  std::ofstream f = open_out(out);
  f << "Inverse Dynamics Generalized Forces (myofem " << limb
    << ")\nversion=1\nnRows=" << moments.size() << "\nnColumns=2\ninDegrees=no\nendheader\ntime\t"
    << joint << "_moment\n";
  for (const recorded::JointMoment& m : moments)
    f << static_cast<double>(m.sim_time_ns) * 1e-9 << "\t" << m.net_torque_n_m << "\n";
  return moments.size();
}

int run(const std::string& recording, const std::string& out_dir, bool sto_only) {
  RecordingReader file(recording);
  Database& db = file.database();
  fs::create_directories(out_dir);
  for (const recorded::Topic& t : file.topics()) {
    const fs::path csv = fs::path(out_dir) / (file_stem(t.name) + ".csv");
    size_t rows = 0;
    if (t.type == "MuscleState_") {
      const std::string muscle = t.name.substr(10, t.name.size() - 10 - 6);  // rt/myofem/<m>/state
      const fs::path sto = fs::path(out_dir) / (muscle + ".sto");
      std::printf("%-40s -> %s (%zu rows)\n", t.name.c_str(), sto.string().c_str(),
                  export_sto(file, t.id, muscle, sto));
      if (sto_only) continue;
      rows = export_scalars(db, "muscle_state", "sim_time_ns, seq", t.id, csv);
    } else if (t.type == "JointState_") {
      const std::string limb = t.name.substr(10, t.name.size() - 10 - 6);  // rt/myofem/<l>/joint
      const fs::path sto = fs::path(out_dir) / (limb + "_joint.sto");
      std::printf("%-40s -> %s (%zu rows)\n", t.name.c_str(), sto.string().c_str(),
                  export_joint_sto(file, t.id, limb, sto));
      if (sto_only) continue;
      const fs::path muscles = fs::path(out_dir) / (file_stem(t.name) + "_muscles.csv");
      std::printf("%-40s -> %s (%zu rows)\n", t.name.c_str(), muscles.string().c_str(),
                  export_scalars(db, "joint_muscle", "seq, muscle_index", t.id, muscles));
      rows = export_scalars(db, "joint_state", "sim_time_ns, seq", t.id, csv);
    } else if (sto_only) {
      continue;
    } else if (t.type == "EmgFrame_") {
      rows = export_emg(file, t.id, csv);
    } else if (t.type == "MotionFrame_") {
      rows = export_motion(file, t.id, csv);
    } else if (t.type == "ServerStatus_") {
      rows = export_scalars(db, "server_status", "wall_time_ns, seq", t.id, csv);
    } else if (t.type == "SurfaceFrame_") {
      rows = export_scalars(db, "surface_frame", "sim_time_ns, seq", t.id, csv);
      const std::string muscle = t.name.substr(10, t.name.size() - 10 - 5);  // rt/myofem/<m>/mesh
      const fs::path pvd = fs::path(out_dir) / (muscle + "_surface.pvd");
      std::printf("%-40s -> %s (%zu frames)\n", t.name.c_str(), pvd.string().c_str(),
                  export_surfaces(file, t.id, muscle, out_dir));
    } else if (t.type == "EmgStreamInfo_") {
      rows = export_scalars(db, "emg_stream_info", "receive_ns", t.id, csv);
    } else if (t.type == "MuscleInfo_") {
      rows = export_scalars(db, "muscle_info", "receive_ns", t.id, csv);
    } else if (t.type == "SurfaceTopology_") {
      rows = export_scalars(db, "surface_topology", "receive_ns", t.id, csv);
    } else {
      continue;
    }
    std::printf("%-40s -> %s (%zu rows)\n", t.name.c_str(), csv.string().c_str(), rows);
  }
  return 0;
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  std::string recording, out = "out/export";
  bool sto_only = false;
  CLI::App app{"myofem-export: a myofem recording to CSV per topic and OpenSim .sto"};
  app.set_version_flag("--version", myofem::version_text("myofem-export"));
  app.add_option("recording", recording, "Recording (.db from myofem-record)")->required();
  app.add_option("--out", out, "Output folder")->capture_default_str();
  app.add_flag("--sto-only", sto_only, "Only the OpenSim storage files");
  try {
    app.parse(argc, argv);
    return myofem::clients::run(recording, out, sto_only);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-export: error: %s\n", e.what());
    return 1;
  }
}
