// myofem-export: a myofem recording (SQLite, from myofem-record) to one CSV per topic, and to
// OpenSim storage files (.sto) of activation and tendon force against time, one per muscle.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "build_info.hpp"
#include "recording_schema.hpp"
#include "sqlite_db.hpp"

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
  {
    Statement v(db, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (!v.next())
      throw std::runtime_error(recording + ": not a myofem recording (no meta.schema_version)");
    const std::string version = v.text(0);
    bool readable = false;
    for (int k = kOldestReadableSchemaVersion; k <= kRecordingSchemaVersion; ++k)
      readable |= version == std::to_string(k);
    if (!readable)
      throw std::runtime_error(recording + ": schema version " + version + ", this program reads " +
                               std::to_string(kOldestReadableSchemaVersion) + " to " +
                               std::to_string(kRecordingSchemaVersion));
  }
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
