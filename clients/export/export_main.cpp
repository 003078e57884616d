// myofem-export: a myofem recording (SQLite, from myofem-record) to one CSV per topic, to
// OpenSim storage files (.sto) of activation and tendon force against time, one per muscle, and
// to a ParaView series (.pvd of .vtu) of each muscle's recorded deforming surface.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/build_info.hpp"
#include "formats/vtk_writer.hpp"
#include "clients/common/recording_schema.hpp"
#include "clients/common/sqlite_db.hpp"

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
size_t export_emg(Database& db, int topic_id, const fs::path& out) {
  std::string labels;
  {
    // The labels come from the stream's info topic, <emg topic>/info.
    Statement q(db,
                "SELECT i.channel_labels FROM emg_stream_info i JOIN topic t ON t.id = i.topic_id "
                "WHERE t.name = (SELECT name FROM topic WHERE id = ?) || '/info' "
                "ORDER BY i.receive_ns DESC LIMIT 1");
    q.bind(1, int64_t{topic_id});
    if (q.next()) labels = q.text(0);
  }
  Statement q(db,
              "SELECT t0_ns, sample_rate_hz, channel_count, samples FROM emg_frame WHERE topic_id "
              "= ? ORDER BY t0_ns, seq");
  q.bind(1, int64_t{topic_id});
  std::ofstream f = open_out(out);
  bool header = false;
  size_t rows = 0;
  while (q.next()) {
    const int64_t t0 = q.integer(0);
    const double fs_hz = q.real(1);
    const int nc = static_cast<int>(q.integer(2));
    std::vector<float> x(q.bytes(3) / sizeof(float));
    std::memcpy(x.data(), q.blob(3), x.size() * sizeof(float));
    if (!header) {
      f << "time_s";
      std::vector<std::string> names;
      size_t start = 0;
      while (!labels.empty() && start <= labels.size()) {
        const size_t comma = labels.find(',', start);
        names.push_back(
            labels.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      for (int c = 0; c < nc; ++c)
        f << "," << (c < static_cast<int>(names.size()) ? names[c] : "ch" + std::to_string(c));
      f << "\n";
      header = true;
    }
    const size_t n = x.size() / static_cast<size_t>(nc);
    for (size_t i = 0; i < n; ++i) {
      f << static_cast<double>(t0) * 1e-9 + static_cast<double>(i) / fs_hz;
      for (int c = 0; c < nc; ++c) f << "," << x[i * nc + c];
      f << "\n";
      ++rows;
    }
  }
  return rows;
}

// Motion frames as samples: time_s (source clock), value (m or rad, as the motion's topic).
size_t export_motion(Database& db, int topic_id, const fs::path& out) {
  Statement q(db,
              "SELECT t0_ns, sample_rate_hz, samples FROM motion_frame WHERE topic_id = ? ORDER BY "
              "t0_ns, seq");
  q.bind(1, int64_t{topic_id});
  std::ofstream f = open_out(out);
  f << "time_s,value\n";
  size_t rows = 0;
  while (q.next()) {
    std::vector<float> x(q.bytes(2) / sizeof(float));
    std::memcpy(x.data(), q.blob(2), x.size() * sizeof(float));
    for (size_t i = 0; i < x.size(); ++i, ++rows)
      f << static_cast<double>(q.integer(0)) * 1e-9 + static_cast<double>(i) / q.real(1) << ","
        << x[i] << "\n";
  }
  return rows;
}

// The surface frames of rt/myofem/<muscle>/mesh as a ParaView series: <muscle>_surface.pvd and
// its <muscle>_surface/surface_NNNNN.vtu, each the muscle's deformed surface (positions as
// published, float32 m) with the triangles and regions of its topology of the same
// mesh_version, and the contractile strain per vertex. Returns the frames written.
size_t export_surfaces(Database& db, int topic_id, const std::string& muscle,
                       const fs::path& out_dir) {
  // The topology of each mesh version, as last received.
  struct Topology {
    Surface surface;
    size_t vertices = 0;
  };
  std::map<int64_t, Topology> topologies;
  {
    Statement q(db,
                "SELECT s.mesh_version, s.rest_positions, s.triangles, s.triangle_region FROM "
                "surface_topology s JOIN topic t ON t.id = s.topic_id WHERE t.name = ? ORDER BY "
                "s.receive_ns");
    q.bind(1, "rt/myofem/" + muscle + "/mesh_topology");
    while (q.next()) {
      Topology& t = topologies[q.integer(0)];
      t = Topology{};
      t.vertices = q.bytes(1) / (3 * sizeof(float));
      std::vector<uint32_t> tri(q.bytes(2) / sizeof(uint32_t));
      std::memcpy(tri.data(), q.blob(2), tri.size() * sizeof(uint32_t));
      const auto* region = static_cast<const uint8_t*>(q.blob(3));
      for (size_t k = 0; k + 2 < tri.size(); k += 3) {
        for (int i = 0; i < 3; ++i)
          if (tri[k + i] >= t.vertices)
            throw std::runtime_error("rt/myofem/" + muscle + "/mesh_topology: triangle " +
                                     std::to_string(k / 3) + " names vertex " +
                                     std::to_string(tri[k + i]) + " of " +
                                     std::to_string(t.vertices));
        t.surface.triangles.push_back(
            {static_cast<int>(tri[k]), static_cast<int>(tri[k + 1]), static_cast<int>(tri[k + 2])});
        t.surface.region_of_triangle.push_back(
            static_cast<Region>(k / 3 < q.bytes(3) ? region[k / 3] : 0));
      }
      t.surface.node_of_vertex.resize(t.vertices);
      for (size_t v = 0; v < t.vertices; ++v) t.surface.node_of_vertex[v] = static_cast<int>(v);
    }
  }
  Statement q(db,
              "SELECT mesh_version, sim_time_ns, positions, strain FROM surface_frame WHERE "
              "topic_id = ? ORDER BY sim_time_ns, seq");
  q.bind(1, int64_t{topic_id});
  const std::string folder = muscle + "_surface";
  fs::create_directories(out_dir / folder);
  io::PvdSeries series((out_dir / (folder + ".pvd")).string());
  size_t frames = 0, without_topology = 0;
  Eigen::Matrix3Xd x;
  std::vector<float> positions, strain_f;
  std::vector<double> strain;
  while (q.next()) {
    const auto t = topologies.find(q.integer(0));
    if (t == topologies.end() || q.bytes(2) != t->second.vertices * 3 * sizeof(float)) {
      ++without_topology;  // recorded before its topology, or of another mesh version
      continue;
    }
    const size_t nv = t->second.vertices;
    positions.resize(3 * nv);
    std::memcpy(positions.data(), q.blob(2), positions.size() * sizeof(float));
    x.resize(3, static_cast<Eigen::Index>(nv));
    for (size_t v = 0; v < nv; ++v)
      for (int i = 0; i < 3; ++i) x(i, static_cast<Eigen::Index>(v)) = positions[3 * v + i];
    strain_f.assign(q.bytes(3) / sizeof(float), 0.0f);
    std::memcpy(strain_f.data(), q.blob(3), strain_f.size() * sizeof(float));
    strain.assign(strain_f.begin(), strain_f.end());
    char name[40];
    std::snprintf(name, sizeof name, "surface_%05zu.vtu", frames++);
    io::write_vtu_surface((out_dir / folder / name).string(), t->second.surface, x, "strain",
                          strain);
    series.add(static_cast<double>(q.integer(1)) * 1e-9, folder + "/" + name);
  }
  if (without_topology > 0)
    std::fprintf(stderr,
                 "myofem-export: %zu surface frames of %s had no recorded topology of their mesh "
                 "version: left out\n",
                 without_topology, muscle.c_str());
  return frames;
}

// OpenSim storage (version 1): time, <muscle>_activation, <muscle>_force.
size_t export_sto(Database& db, int topic_id, const std::string& muscle, const fs::path& out) {
  Statement n(db, "SELECT COUNT(*) FROM muscle_state WHERE topic_id = ?");
  n.bind(1, int64_t{topic_id});
  n.next();
  const int64_t rows = n.integer(0);
  std::ofstream f = open_out(out);
  f << muscle << " activation and tendon force (myofem)\nversion=1\nnRows=" << rows
    << "\nnColumns=3\ninDegrees=no\nendheader\ntime\t" << muscle << "_activation\t" << muscle
    << "_force\n";
  Statement q(db,
              "SELECT sim_time_ns, activation, force_n FROM muscle_state WHERE topic_id = ? ORDER "
              "BY sim_time_ns, seq");
  q.bind(1, int64_t{topic_id});
  size_t written = 0;
  while (q.next()) {
    f << static_cast<double>(q.integer(0)) * 1e-9 << "\t" << q.real(1) << "\t" << q.real(2) << "\n";
    ++written;
  }
  return written;
}

int run(const std::string& recording, const std::string& out_dir, bool sto_only) {
  if (!fs::exists(recording)) throw std::runtime_error(recording + ": no such file");
  Database db(recording, false);
  require_readable_recording(db, recording);
  fs::create_directories(out_dir);
  Statement topics(db, "SELECT id, name, type FROM topic ORDER BY name");
  struct T {
    int id;
    std::string name, type;
  };
  std::vector<T> list;
  while (topics.next())
    list.push_back({static_cast<int>(topics.integer(0)), topics.text(1), topics.text(2)});
  for (const T& t : list) {
    const fs::path csv = fs::path(out_dir) / (file_stem(t.name) + ".csv");
    size_t rows = 0;
    if (t.type == "MuscleState_") {
      const std::string muscle = t.name.substr(10, t.name.size() - 10 - 6);  // rt/myofem/<m>/state
      const fs::path sto = fs::path(out_dir) / (muscle + ".sto");
      std::printf("%-40s -> %s (%zu rows)\n", t.name.c_str(), sto.string().c_str(),
                  export_sto(db, t.id, muscle, sto));
      if (sto_only) continue;
      rows = export_scalars(db, "muscle_state", "sim_time_ns, seq", t.id, csv);
    } else if (sto_only) {
      continue;
    } else if (t.type == "EmgFrame_") {
      rows = export_emg(db, t.id, csv);
    } else if (t.type == "MotionFrame_") {
      rows = export_motion(db, t.id, csv);
    } else if (t.type == "ServerStatus_") {
      rows = export_scalars(db, "server_status", "wall_time_ns, seq", t.id, csv);
    } else if (t.type == "SurfaceFrame_") {
      rows = export_scalars(db, "surface_frame", "sim_time_ns, seq", t.id, csv);
      const std::string muscle = t.name.substr(10, t.name.size() - 10 - 5);  // rt/myofem/<m>/mesh
      const fs::path pvd = fs::path(out_dir) / (muscle + "_surface.pvd");
      std::printf("%-40s -> %s (%zu frames)\n", t.name.c_str(), pvd.string().c_str(),
                  export_surfaces(db, t.id, muscle, out_dir));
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
