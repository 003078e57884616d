#include "setup/daemon_config.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "emg/emg_excitation.hpp"
#include "formats/emg_recording.hpp"
#include "msgs/names.hpp"
#include "setup/yaml_reader.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

// What an MVC trial calibrates: a muscle's run config, on the channel of the trial's
// recording that is its stream's.
struct MvcTrial {
  const RunConfig& run;
  const std::string& muscle;
  double sample_rate_hz;      // its stream's
  int channel = 0;            // its index in the stream (and the recording, unless labelled)
  std::string label;          // a limb's muscle: its channel's label, found in the recording
  double volts_per_unit = 0;  // of the recording (0: in volts)
};

// Peak envelope of the muscle's channel over its config's MVC window of a recorded MVC trial.
double calibrate_from(const MvcTrial& m, const std::string& file) {
  EmgRecording rec = read_emg(file);
  // In volts, as the stream is: a file in counts by the factor its replay takes too.
  if (m.volts_per_unit != 0) to_volts(&rec, m.volts_per_unit);
  if (std::abs(rec.sample_rate_hz - m.sample_rate_hz) > 1e-9)
    throw std::runtime_error(file + ": sampled at " + std::to_string(rec.sample_rate_hz) +
                             " Hz, but muscle '" + m.muscle + "' expects " +
                             std::to_string(m.sample_rate_hz) + " Hz");
  int channel = m.channel;
  if (!m.label.empty()) {
    for (size_t c = 0; c < rec.channels.size(); ++c)
      if (rec.channels[c] == m.label) channel = static_cast<int>(c);
  }
  if (channel >= static_cast<int>(rec.data.size()))
    throw std::runtime_error(file + ": has " + std::to_string(rec.data.size()) +
                             " channels; muscle '" + m.muscle + "' uses channel " +
                             std::to_string(channel));
  const std::vector<double>& x = rec.data[channel];
  const auto index = [&](double t) {
    const double i = std::max(0.0, (t - rec.start_time_s) * rec.sample_rate_hz);
    return static_cast<size_t>(std::min<double>(i, static_cast<double>(x.size())));
  };
  const size_t begin = index(m.run.mvc_window_start_s), end = index(m.run.mvc_window_end_s);
  if (begin >= end)
    throw std::runtime_error(m.run.path + ": emg.mvc_window_s lies outside " + file);
  const double mvc = calibrate_mvc(m.run.emg, rec.sample_rate_hz, x, begin, end);
  if (!(mvc > 0)) throw std::runtime_error(file + ": channel is flat, no MVC in it");
  return mvc;
}

// A hosted entry's `step_s` and `threads`, when given, in place of its simulation config's.
void read_live_step(YamlReader& r, const YAML::Node& m, const std::string& p, RunConfig* run) {
  if (m["step_s"]) {
    r.number(m, "step_s", p, &run->sim.step);
    if (!(run->sim.step > 0 && run->sim.step <= 0.05))
      r.fail(m["step_s"],
             "'" + p + ".step_s' = " + std::to_string(run->sim.step) + ": accepted (0, 0.05] s");
  }
  if (m["threads"]) {
    r.integer(m, "threads", p, &run->threads);
    if (run->threads != 1 && run->threads != 2)
      r.fail(m["threads"],
             "'" + p + ".threads' = " + std::to_string(run->threads) + ": accepted 1 or 2");
  }
}

// The `limbs` list: each entry's keys, its limb config, its stream and each muscle's MVC.
void read_limbs(YamlReader& r, const YAML::Node& ls, const std::string& path,
                std::set<std::string>* names, DaemonConfig* cfg) {
  if (!ls.IsSequence()) r.fail(ls, "'limbs' must be a list of limbs");
  cfg->lines["limbs"] = ls.Mark().line + 1;
  for (size_t i = 0; i < ls.size(); ++i) {
    const std::string p = "limbs[" + std::to_string(i) + "]";
    YAML::Node holder;
    holder[p] = ls[i];
    const YAML::Node m =
        r.section(holder, p, p,
                  {"name", "limb", "emg_stream", "channels", "sample_rate_hz", "motion_rate_hz",
                   "mvc_calibration", "mvc_calibration_volts_per_unit", "step_s", "threads"});
    if (!m) r.fail(ls[i], "'" + p + "' must be a map");
    LimbHostConfig h;
    std::string file;
    if (!m["limb"]) r.fail(m, "'" + p + ".limb' is required (a limb's config file)");
    r.get(m, "limb", p, &file, "a file name");
    r.get(m, "emg_stream", p, &h.emg_stream, "a string");
    h.channels = r.names(m, "channels", p);
    r.number(m, "sample_rate_hz", p, &h.sample_rate_hz);
    r.number(m, "motion_rate_hz", p, &h.motion_rate_hz);
    r.get(m, "mvc_calibration", p, &h.mvc_calibration, "a file name");
    r.number(m, "mvc_calibration_volts_per_unit", p, &h.mvc_calibration_volts_per_unit);
    try {
      h.limb = load_limb_config(resolve_beside(path, file));
    } catch (const std::runtime_error& e) {
      r.fail(m["limb"], "'" + p + ".limb' = '" + file + "': " + e.what());
    }
    h.name = h.limb.name;
    r.get(m, "name", p, &h.name, "a string");
    const auto hosted = [&](const std::string& name, const YAML::Node& at, const std::string& key) {
      if (!msgs::valid_name(name))
        r.fail(at, "'" + key + "' = '" + name + "': accepted " + std::string(msgs::kNameRule) +
                       " (not 'emg' or 'muscles')");
      if (!names->insert(name).second)
        r.fail(at, "'" + key + "' = '" + name + "' is hosted twice (every hosted name is a topic)");
    };
    hosted(h.name, m["name"] ? m["name"] : m["limb"], p + ".name");
    for (const LimbMuscleConfig& mc : h.limb.muscles)
      hosted(mc.name, m["limb"], p + ".limb's muscle");
    if (!msgs::valid_name(h.emg_stream))
      r.fail(m["emg_stream"] ? m["emg_stream"] : ls[i], "'" + p + ".emg_stream' = '" +
                                                            h.emg_stream + "': accepted " +
                                                            std::string(msgs::kNameRule));
    if (h.channels.size() > 256) r.fail(m["channels"], "'" + p + ".channels': at most 256");
    if (!(h.sample_rate_hz >= 100 && h.sample_rate_hz <= 100000))
      r.fail(m["sample_rate_hz"], "'" + p +
                                      ".sample_rate_hz' = " + std::to_string(h.sample_rate_hz) +
                                      ": accepted 100..100000 Hz");
    if (!(h.motion_rate_hz >= 1 && h.motion_rate_hz <= 10000))
      r.fail(m["motion_rate_hz"], "'" + p + ".motion_rate_hz' = " +
                                      std::to_string(h.motion_rate_hz) + ": accepted 1..10000 Hz");
    for (LimbMuscleConfig& mc : h.limb.muscles) read_live_step(r, m, p, &mc.run);
    h.mvc_calibration = resolve_beside(path, h.mvc_calibration);
    for (LimbMuscleConfig& mc : h.limb.muscles) {
      int channel = -1;
      for (size_t c = 0; c < h.channels.size(); ++c)
        if (h.channels[c] == mc.channel) channel = static_cast<int>(c);
      if (channel < 0) {
        std::string list;
        for (const auto& c : h.channels) list += (list.empty() ? "" : ", ") + c;
        r.fail(m["channels"], "'" + p + ".channels' (" + list + ") lacks '" + mc.channel +
                                  "', the channel of the limb's muscle '" + mc.name + "'");
      }
      try {
        validate_emg_params(mc.run.emg, h.sample_rate_hz, "emg");
      } catch (const std::invalid_argument& e) {
        try {
          mc.run.fail(e);
        } catch (const std::runtime_error& named) {
          r.fail(m["limb"], "'" + p + ".limb' = '" + file + "': " + named.what());
        }
      }
      double mvc = mc.run.calibrate_mvc ? 0 : mc.run.emg.mvc;
      if (!(mvc > 0)) {
        if (h.mvc_calibration.empty())
          r.fail(ls[i], "'" + p + "': a live stream cannot calibrate muscle '" + mc.name +
                            "''s MVC from the whole recording (" + mc.run.path +
                            " says emg.mvc: calibrate): give " + p +
                            ".mvc_calibration (a recording of an MVC trial with its channel, '" +
                            mc.channel + "')");
        try {
          mvc = calibrate_from(MvcTrial{mc.run, mc.name, h.sample_rate_hz, channel, mc.channel,
                                        h.mvc_calibration_volts_per_unit},
                               h.mvc_calibration);
        } catch (const std::runtime_error& e) {
          r.fail(m["mvc_calibration"],
                 "'" + p + ".mvc_calibration' = '" + h.mvc_calibration + "': " + e.what());
        }
      }
      mc.run.emg.mvc = mvc;
      h.mvc.push_back(mvc);
    }
    cfg->limbs.push_back(std::move(h));
  }
}

}  // namespace

void DaemonConfig::fail(const std::exception& e) const { fail_at_key(path, lines, e); }

DaemonConfig load_daemon_config(const std::string& path, KeyLog* log) {
  DaemonConfig cfg;
  cfg.path = path;
  const YAML::Node root = load_yaml_map(path);
  YamlReader r(path, &cfg.lines, log);
  const std::set<std::string> sections = {"daemon", "dds", "muscles", "limbs"};
  for (const auto& kv : root)
    if (!sections.count(kv.first.as<std::string>()))
      r.fail(kv.first, "unknown section '" + kv.first.as<std::string>() +
                           "' (accepted: daemon, dds, muscles, limbs)");

  const YAML::Node d = r.section(root, "daemon", "daemon",
                                 {"mesh_rate_hz", "status_rate_hz", "stale_timeout_s", "max_lag_s",
                                  "max_gap_s", "max_frame_samples", "queue_frames", "motion_wait_s",
                                  "deterministic", "realtime", "log_level"});
  r.number(d, "mesh_rate_hz", "daemon", &cfg.mesh_rate_hz);
  r.number(d, "status_rate_hz", "daemon", &cfg.status_rate_hz);
  r.number(d, "stale_timeout_s", "daemon", &cfg.stale_timeout_s);
  r.number(d, "max_lag_s", "daemon", &cfg.max_lag_s);
  r.number(d, "max_gap_s", "daemon", &cfg.max_gap_s);
  r.integer(d, "max_frame_samples", "daemon", &cfg.max_frame_samples);
  r.integer(d, "queue_frames", "daemon", &cfg.queue_frames);
  r.number(d, "motion_wait_s", "daemon", &cfg.motion_wait_s);
  r.boolean(d, "deterministic", "daemon", &cfg.deterministic);
  r.boolean(d, "realtime", "daemon", &cfg.realtime);
  cfg.log_level = r.choice(d, "log_level", "daemon", cfg.log_level,
                           {"trace", "debug", "info", "warn", "error", "off"});

  const YAML::Node dds = r.section(root, "dds", "dds", {"domain_id", "config"});
  int domain = 0;
  r.integer(dds, "domain_id", "dds", &domain);
  r.get(dds, "config", "dds", &cfg.dds_config, "a file name");
  cfg.dds_config = resolve_beside(path, cfg.dds_config);

  const YAML::Node ms = root["muscles"] ? root["muscles"] : YAML::Node(YAML::NodeType::Sequence);
  const YAML::Node ls = root["limbs"];
  if (!ms.IsSequence() || (ms.size() == 0 && !(ls && ls.IsSequence() && ls.size() > 0)))
    throw std::runtime_error(path + ":" + std::to_string(root["muscles"] ? ms.Mark().line + 1 : 1) +
                             ": 'muscles' must be a list of at least one muscle (or 'limbs' of "
                             "at least one limb)");
  if (root["muscles"]) cfg.lines["muscles"] = ms.Mark().line + 1;
  std::set<std::string> names;
  for (size_t i = 0; i < ms.size(); ++i) {
    const std::string p = "muscles[" + std::to_string(i) + "]";
    YAML::Node holder;
    holder[p] = ms[i];
    const YAML::Node m = r.section(holder, p, p,
                                   {"name", "simulation", "emg_stream", "channel", "channel_count",
                                    "sample_rate_hz", "motion_rate_hz", "mvc", "mvc_calibration",
                                    "mvc_calibration_volts_per_unit", "step_s", "threads"});
    if (!m) r.fail(ms[i], "'" + p + "' must be a map");
    MuscleHostConfig h;
    std::string sim = "paper.yaml";
    r.get(m, "name", p, &h.name, "a string");
    r.get(m, "simulation", p, &sim, "a file name");
    r.get(m, "emg_stream", p, &h.emg_stream, "a string");
    r.integer(m, "channel", p, &h.channel);
    r.integer(m, "channel_count", p, &h.channel_count);
    r.number(m, "sample_rate_hz", p, &h.sample_rate_hz);
    r.number(m, "motion_rate_hz", p, &h.motion_rate_hz);
    r.number(m, "mvc", p, &h.mvc);
    r.get(m, "mvc_calibration", p, &h.mvc_calibration, "a file name");
    r.number(m, "mvc_calibration_volts_per_unit", p, &h.mvc_calibration_volts_per_unit);
    if (!msgs::valid_name(h.name))
      r.fail(m["name"] ? m["name"] : ms[i], "'" + p + ".name' = '" + h.name + "': accepted " +
                                                std::string(msgs::kNameRule) +
                                                " (not 'emg' or 'muscles')");
    if (!names.insert(h.name).second)
      r.fail(m["name"], "'" + p + ".name' = '" + h.name + "' is hosted twice");
    if (!msgs::valid_name(h.emg_stream))
      r.fail(m["emg_stream"] ? m["emg_stream"] : ms[i], "'" + p + ".emg_stream' = '" +
                                                            h.emg_stream + "': accepted " +
                                                            std::string(msgs::kNameRule));
    // Errors in the files a muscle names (its simulation config, its MVC trial) name that
    // file and line, and this config's key that brought it in.
    const auto in_named_file = [&](const char* key, const std::string& value, auto&& read) {
      try {
        read();
      } catch (const std::runtime_error& e) {
        r.fail(m[key] ? m[key] : ms[i], "'" + p + "." + key + "' = '" + value + "': " + e.what());
      }
    };
    in_named_file("simulation", sim, [&] { h.run = load_run_config(resolve_beside(path, sim)); });
    read_live_step(r, m, p, &h.run);
    h.mvc_calibration = resolve_beside(path, h.mvc_calibration);
    try {
      if (h.channel_count < 1 || h.channel_count > 256)
        throw std::invalid_argument(p + ".channel_count = " + std::to_string(h.channel_count) +
                                    ": accepted 1..256");
      if (h.channel < 0 || h.channel >= h.channel_count)
        throw std::invalid_argument(p + ".channel = " + std::to_string(h.channel) +
                                    ": accepted 0.." + std::to_string(h.channel_count - 1));
      if (!(h.sample_rate_hz >= 100 && h.sample_rate_hz <= 100000))
        throw std::invalid_argument(p + ".sample_rate_hz = " + std::to_string(h.sample_rate_hz) +
                                    ": accepted 100..100000 Hz");
      if (!(h.motion_rate_hz >= 1 && h.motion_rate_hz <= 10000))
        throw std::invalid_argument(p + ".motion_rate_hz = " + std::to_string(h.motion_rate_hz) +
                                    ": accepted 1..10000 Hz");
      if (cfg.lines.count(p + ".mvc") && !(h.mvc > 0))
        throw std::invalid_argument(p + ".mvc = " + std::to_string(h.mvc) + ": must be > 0");
    } catch (const std::invalid_argument& e) {
      cfg.fail(e);
    }
    in_named_file("simulation", sim, [&] {
      try {
        validate_emg_params(h.run.emg, h.sample_rate_hz, "emg");
      } catch (const std::invalid_argument& e) {
        h.run.fail(e);
      }
    });
    if (!(h.mvc > 0) && !h.run.calibrate_mvc) h.mvc = h.run.emg.mvc;
    if (!(h.mvc > 0)) {
      if (h.mvc_calibration.empty())
        r.fail(ms[i], "'" + p + "': a live stream cannot calibrate MVC from the whole recording (" +
                          h.run.path + " says emg.mvc: calibrate): give " + p + ".mvc (V) or " + p +
                          ".mvc_calibration (a recording of an MVC trial)");
      in_named_file("mvc_calibration", h.mvc_calibration, [&] {
        h.mvc = calibrate_from(MvcTrial{h.run, h.name, h.sample_rate_hz, h.channel, "",
                                        h.mvc_calibration_volts_per_unit},
                               h.mvc_calibration);
      });
    }
    h.run.emg.mvc = h.mvc;
    cfg.muscles.push_back(std::move(h));
  }
  if (ls) read_limbs(r, ls, path, &names, &cfg);

  try {
    if (domain < 0 || domain > 230)
      throw std::invalid_argument("dds.domain_id = " + std::to_string(domain) +
                                  ": accepted 0..230");
    cfg.domain_id = static_cast<uint32_t>(domain);
    const auto positive = [](const char* key, double v, double lo, double hi, const char* unit) {
      if (!(v >= lo && v <= hi))
        throw std::invalid_argument(std::string(key) + " = " + std::to_string(v) + ": accepted " +
                                    std::to_string(lo) + ".." + std::to_string(hi) + " " + unit);
    };
    positive("daemon.mesh_rate_hz", cfg.mesh_rate_hz, 1, 1000, "Hz");
    positive("daemon.status_rate_hz", cfg.status_rate_hz, 0.1, 100, "Hz");
    positive("daemon.stale_timeout_s", cfg.stale_timeout_s, 0.01, 60, "s");
    positive("daemon.max_lag_s", cfg.max_lag_s, 0.005, 60, "s");
    positive("daemon.max_gap_s", cfg.max_gap_s, 0, 60, "s");
    positive("daemon.max_frame_samples", cfg.max_frame_samples, 1, 1 << 20, "samples");
    positive("daemon.queue_frames", cfg.queue_frames, 4, 1 << 16, "frames");
    positive("daemon.motion_wait_s", cfg.motion_wait_s, 0, 1, "s");
    if (!cfg.dds_config.empty() && !fs::exists(cfg.dds_config))
      throw std::invalid_argument("dds.config = " + cfg.dds_config + ": no such file");
  } catch (const std::invalid_argument& e) {
    cfg.fail(e);
  }
  return cfg;
}

}  // namespace myofem::io
