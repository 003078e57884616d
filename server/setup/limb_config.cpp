#include "setup/limb_config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "setup/muscle_loader.hpp"
#include "setup/yaml_reader.hpp"

namespace myofem::io {
namespace {

// The reader's [x, y, z] as a vector.
Eigen::Vector3d read_vector(YamlReader& r, const YAML::Node& sec, const std::string& key,
                            const std::string& path, const char* unit) {
  const std::array<double, 3> v = r.triple(sec, key, path, unit);
  return {v[0], v[1], v[2]};
}

}  // namespace

bool is_limb_config(const std::string& path) {
  return static_cast<bool>(load_yaml_map(path)["limb"]);
}

LimbConfig load_limb_config(const std::string& path) {
  LimbConfig cfg;
  cfg.path = path;
  const YAML::Node root = load_yaml_map(path);
  YamlReader r(path, &cfg.lines);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "limb" && key != "muscles")
      r.fail(kv.first, "unknown section '" + key + "' (accepted: limb, muscles)");
  }
  const YAML::Node limb =
      r.section(root, "limb", "limb", {"name", "bodies", "hinge", "mode", "free"});
  if (!limb) throw std::runtime_error(path + ":1: a limb's config needs its 'limb' section");
  r.get(limb, "name", "limb", &cfg.name, "a string");
  cfg.bodies = r.names(limb, "bodies", "limb");
  const std::set<std::string> bodies(cfg.bodies.begin(), cfg.bodies.end());
  if (bodies.size() != cfg.bodies.size())
    r.fail(limb["bodies"], "'limb.bodies' names a body twice");
  const auto body = [&](const YAML::Node& sec, const std::string& key, const std::string& p) {
    std::string b;
    if (!sec[key]) r.fail(sec, "'" + p + "." + key + "' is required (a body of limb.bodies)");
    r.get(sec, key, p, &b, "a body name");
    if (!bodies.count(b)) {
      std::string list;
      for (const auto& n : cfg.bodies) list += (list.empty() ? "" : ", ") + n;
      r.fail(sec[key],
             "'" + p + "." + key + "' = '" + b + "': not a body of the limb (" + list + ")");
    }
    return b;
  };

  const YAML::Node h = r.section(limb, "hinge", "limb.hinge",
                                 {"name", "parent", "child", "axis", "centre", "range_deg"});
  if (!h) r.fail(limb, "'limb.hinge' is required");
  cfg.hinge.name = "joint";
  r.get(h, "name", "limb.hinge", &cfg.hinge.name, "a string");
  cfg.hinge.parent = body(h, "parent", "limb.hinge");
  cfg.hinge.child = body(h, "child", "limb.hinge");
  const Eigen::Vector3d axis = read_vector(r, h, "axis", "limb.hinge", "a direction");
  if (!(axis.norm() > 1e-12)) r.fail(h["axis"], "'limb.hinge.axis' must not be zero");
  cfg.hinge.axis = axis.normalized();
  cfg.hinge.centre = read_vector(r, h, "centre", "limb.hinge", "m, in the meshes' frame");
  if (const YAML::Node range = h["range_deg"]) {
    if (!range.IsSequence() || range.size() != 2)
      r.fail(range, "'limb.hinge.range_deg' must be [min, max] (degrees)");
    double lo = 0, hi = 0;
    try {
      lo = range[0].as<double>();
      hi = range[1].as<double>();
    } catch (const YAML::BadConversion&) {
      r.fail(range, "'limb.hinge.range_deg' must be two numbers (degrees)");
    }
    if (!(lo <= 0 && hi >= 0 && std::isfinite(lo) && std::isfinite(hi)))
      r.fail(range, "'limb.hinge.range_deg' = [" + std::to_string(lo) + ", " + std::to_string(hi) +
                        "]: must hold 0, the rest pose the meshes were built in");
    cfg.hinge.min_angle = lo * M_PI / 180;
    cfg.hinge.max_angle = hi * M_PI / 180;
  }
  if (cfg.hinge.parent == cfg.hinge.child)
    r.fail(h["child"], "'limb.hinge.child' must be another body than its parent");

  const std::string mode =
      r.choice(limb, "mode", "limb", "isometric", {"isometric", "driven", "free"});
  cfg.mode = mode == "free"     ? JointMode::kFree
             : mode == "driven" ? JointMode::kDriven
                                : JointMode::kIsometric;
  const YAML::Node f =
      r.section(limb, "free", "limb.free",
                {"mass_kg", "centre_of_mass", "inertia_kg_m2", "gravity", "external_torque_n_m"});
  if (cfg.mode == JointMode::kFree) {
    if (!f)
      r.fail(limb,
             "'limb.mode' free needs 'limb.free': the child's mass_kg, "
             "centre_of_mass, inertia_kg_m2, and gravity");
    r.number(f, "mass_kg", "limb.free", &cfg.child.mass);
    r.number(f, "inertia_kg_m2", "limb.free", &cfg.child.inertia_about_axis);
    r.number(f, "external_torque_n_m", "limb.free", &cfg.external_torque);
    cfg.child.centre_of_mass = read_vector(r, f, "centre_of_mass", "limb.free", "m");
    cfg.gravity = read_vector(r, f, "gravity", "limb.free", "m/s^2");
    if (!(cfg.child.inertia_about_axis > 0))
      r.fail(f["inertia_kg_m2"] ? f["inertia_kg_m2"] : f,
             "'limb.free.inertia_kg_m2' must be > 0 (about the hinge axis): a body with no "
             "inertia cannot turn freely");
    if (!(cfg.child.mass >= 0)) r.fail(f["mass_kg"], "'limb.free.mass_kg' must be >= 0");
  } else if (f) {
    r.fail(f, "'limb.free' is for 'limb.mode: free' (the mode is " + mode + ")");
  }

  const YAML::Node ms = root["muscles"];
  if (!ms || !ms.IsSequence() || ms.size() == 0)
    throw std::runtime_error(path + ":" + std::to_string(ms ? ms.Mark().line + 1 : 1) +
                             ": 'muscles' must be a list of at least one muscle");
  std::set<std::string> names;
  for (size_t i = 0; i < ms.size(); ++i) {
    const std::string p = "muscles[" + std::to_string(i) + "]";
    YAML::Node holder;
    holder[p] = ms[i];
    const YAML::Node m =
        r.section(holder, p, p, {"name", "simulation", "channel", "offset", "attachments"});
    if (!m) r.fail(ms[i], "'" + p + "' must be a map");
    LimbMuscleConfig mc;
    mc.name = "muscle" + std::to_string(i);
    r.get(m, "name", p, &mc.name, "a string");
    if (!names.insert(mc.name).second)
      r.fail(m["name"], "'" + p + ".name' = '" + mc.name + "' twice");
    std::string sim;
    if (!m["simulation"]) r.fail(m, "'" + p + ".simulation' is required (a muscle's config)");
    r.get(m, "simulation", p, &sim, "a file name");
    try {
      mc.run = load_run_config(resolve_beside(path, sim));
    } catch (const std::runtime_error& e) {
      r.fail(m["simulation"], "'" + p + ".simulation' = '" + sim + "': " + e.what());
    }
    // One clock: every muscle's config steps as the first's does (before --step-s or a daemon's
    // limbs[].step_s sets them all alike: the configs themselves must agree).
    if (!cfg.muscles.empty() && mc.run.sim.step != cfg.muscles.front().run.sim.step) {
      char what[320];
      std::snprintf(what, sizeof what,
                    "'%s.simulation' = '%s' steps every %g s, muscle '%s' (muscles[0]) every "
                    "%g s: a limb's muscles step on one clock (their fem.step_s)",
                    p.c_str(), sim.c_str(), mc.run.sim.step, cfg.muscles.front().name.c_str(),
                    cfg.muscles.front().run.sim.step);
      r.fail(m["simulation"], what);
    }
    if (!m["channel"]) r.fail(m, "'" + p + ".channel' is required (the EMG channel's label)");
    r.get(m, "channel", p, &mc.channel, "a channel label");
    if (m["offset"]) mc.offset = read_vector(r, m, "offset", p, "m");
    const YAML::Node a = m["attachments"];
    if (!a || !a.IsMap() || a.size() == 0)
      r.fail(a ? a : m, "'" + p +
                            ".attachments' must map each attachment to its body "
                            "({origin: <body>, insertion: <body>})");
    cfg.lines[p + ".attachments"] = a.Mark().line + 1;
    for (const auto& kv : a) {
      const std::string at = kv.first.as<std::string>();
      cfg.lines[p + ".attachments." + at] = kv.first.Mark().line + 1;
      mc.body_of[at] = body(a, at, p + ".attachments");
    }
    cfg.muscles.push_back(std::move(mc));
  }
  return cfg;
}

LimbDefinition load_limb(const LimbConfig& cfg, const std::vector<std::string>& channels) {
  LimbDefinition limb;
  limb.name = cfg.name;
  limb.bodies = cfg.bodies;
  limb.hinge = cfg.hinge;
  for (size_t i = 0; i < cfg.muscles.size(); ++i) {
    const LimbMuscleConfig& mc = cfg.muscles[i];
    const std::string p = "muscles[" + std::to_string(i) + "]";
    // Each message names its key: fail_at_key gives the line.
    const auto fail = [&](const std::string& what) {
      fail_at_key(cfg.path, cfg.lines, std::runtime_error(what));
    };
    LimbMuscle m;
    m.muscle = load_muscle(mc.run, mc.name).definition;
    m.muscle.mesh.rest.colwise() += mc.offset;
    for (auto& line : m.muscle.fibers.lines)
      for (Eigen::Vector3d& q : line) q += mc.offset;
    m.config = mc.run.sim;
    m.emg = mc.run.emg;  // its filters; the MVC as the config has it (a caller calibrating sets it)
    for (const Attachment& at : m.muscle.attachments) {
      const auto b = mc.body_of.find(at.name);
      if (b == mc.body_of.end())
        fail("'" + p + ".attachments' gives no body for attachment '" + at.name + "' of " +
             mc.run.path);
      m.body_of_attachment.push_back(b->second);
    }
    for (const auto& [name, b] : mc.body_of) {
      bool found = false;
      for (const Attachment& at : m.muscle.attachments) found = found || at.name == name;
      if (!found)
        fail("'" + p + ".attachments." + name + "': " + mc.run.path + " has no attachment '" +
             name + "'");
    }
    m.emg_channel = -1;
    for (size_t c = 0; c < channels.size(); ++c)
      if (channels[c] == mc.channel) m.emg_channel = static_cast<int>(c);
    if (m.emg_channel < 0) {
      std::string list;
      for (const auto& c : channels) list += (list.empty() ? "" : ", ") + c;
      fail("'" + p + ".channel' = '" + mc.channel +
           "': the EMG recording has no such channel (it has " + list + ")");
    }
    limb.muscles.push_back(std::move(m));
  }
  try {
    validate_limb(limb, static_cast<int>(channels.size()));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(cfg.path + ": " + e.what());
  }
  return limb;
}

}  // namespace myofem::io
