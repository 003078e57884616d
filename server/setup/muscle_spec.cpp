#include "setup/muscle_spec.hpp"

#include <cmath>
#include <filesystem>

#include "setup/yaml_reader.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem::io {
namespace {

// Most traced fibers and Hill elements per fiber a config may ask for.
constexpr int kMaxFibers = 10000;
constexpr int kMaxFiberElements = 200;

// The reader's [x, y, z] as a vector: a point (kPoint, in the mesh file's units) or a direction.
constexpr const char* kPoint = "file units";
constexpr const char* kDirection = "a direction";
Eigen::Vector3d read_vector(YamlReader& r, const YAML::Node& sec, const std::string& key,
                            const std::string& path, const char* unit) {
  const std::array<double, 3> v = r.triple(sec, key, path, unit);
  return {v[0], v[1], v[2]};
}

double read_number(YamlReader& r, const YAML::Node& sec, const std::string& key,
                   const std::string& path) {
  if (!sec[key]) r.fail(sec, "'" + path + "." + key + "' is required");
  double v = 0;
  r.number(sec, key, path, &v);
  return v;
}

NodeSelection read_geometry(YamlReader& r, const YAML::Node& a, const std::string& path,
                            const std::string& kind) {
  const std::string p = path + "." + kind;
  if (kind == "plane") {
    const YAML::Node s = r.section(a, "plane", p, {"point", "normal", "distance"});
    if (!s["point"] || !s["normal"]) r.fail(s, "'" + p + "' needs point, normal and distance");
    return PlaneSelection{.point = read_vector(r, s, "point", p, kPoint),
                          .normal = read_vector(r, s, "normal", p, kDirection),
                          .distance = read_number(r, s, "distance", p)};
  }
  if (kind == "box") {
    const YAML::Node s = r.section(a, "box", p, {"min", "max"});
    if (!s["min"] || !s["max"]) r.fail(s, "'" + p + "' needs min and max");
    return BoxSelection{.min = read_vector(r, s, "min", p, kPoint),
                        .max = read_vector(r, s, "max", p, kPoint)};
  }
  const YAML::Node s = r.section(a, "sphere", p, {"centre", "radius"});
  if (!s["centre"]) r.fail(s, "'" + p + "' needs centre and radius");
  return SphereSelection{.centre = read_vector(r, s, "centre", p, kPoint),
                         .radius = read_number(r, s, "radius", p)};
}

AttachmentSpec read_attachment(YamlReader& r, const YAML::Node& atts, const std::string& name) {
  const std::string p = "attachments." + name;
  const YAML::Node a = r.section(atts, name, p,
                                 {"surface", "plane", "box", "sphere", "kind", "line_of_action",
                                  "motion", "joint_axis", "joint_center", "tendon"});
  if (!a) r.fail(atts, "'" + p + "' is required");
  AttachmentSpec spec;
  spec.name = name;
  int ways = 0;
  if (a["surface"]) {
    r.get(a, "surface", p, &spec.surface, "a surface group name");
    ++ways;
  }
  for (const char* kind : {"plane", "box", "sphere"}) {
    if (!a[kind]) continue;
    spec.geometry = read_geometry(r, a, p, kind);
    try {
      validate_selection(*spec.geometry, p + "." + kind);
    } catch (const std::invalid_argument& e) {
      r.fail(a[kind], e.what());
    }
    ++ways;
  }
  if (ways != 1)
    r.fail(a, "'" + p + "' must select its nodes one way: surface (a physical surface group), " +
                  "plane, box or sphere");
  if (a["line_of_action"]) {
    if (name != "insertion")
      r.fail(a["line_of_action"], "'" + p + ".line_of_action': only the insertion takes one");
    spec.line_of_action = read_vector(r, a, "line_of_action", p, kDirection);
    if (!(spec.line_of_action->norm() > 0))
      r.fail(a["line_of_action"], "'" + p + ".line_of_action' must not be zero");
  }
  if (a["tendon"]) {
    if (name != "insertion")
      r.fail(a["tendon"], "'" + p + ".tendon': only the insertion takes a tendon");
    const std::string t = p + ".tendon";
    const YAML::Node s = r.section(a, "tendon", t, {"to", "stiffness_n_per_m"});
    if (!s["to"] || !s["stiffness_n_per_m"])
      r.fail(s, "'" + t + "' needs to (the point it inserts on, in the mesh file's units) and " +
                    "stiffness_n_per_m");
    spec.tendon_to = read_vector(r, s, "to", t, kPoint);
    spec.tendon_stiffness = read_number(r, s, "stiffness_n_per_m", t);
    if (!(spec.tendon_stiffness > 0 && std::isfinite(spec.tendon_stiffness)))
      r.fail(s["stiffness_n_per_m"],
             "'" + t + ".stiffness_n_per_m' must be > 0 N/m (a tendon's E A / L)");
  }
  const bool driven = r.choice(a, "kind", p, "fixed", {"fixed", "driven"}) == "driven";
  for (const char* key : {"motion", "joint_axis", "joint_center"})
    if (!driven && a[key])
      r.fail(a[key], "'" + p + "." + key + "': only a driven attachment (kind: driven) takes one");
  if (!driven) return spec;
  const bool turns =
      r.choice(a, "motion", p, "translation", {"translation", "rotation"}) == "rotation";
  if (!turns) {
    if (name != "insertion")
      r.fail(a, "'" + p + "': only the insertion is driven along the line of action (motion: " +
                    "translation); turn another attachment with motion: rotation");
    for (const char* key : {"joint_axis", "joint_center"})
      if (a[key]) r.fail(a[key], "'" + p + "." + key + "': only a rotation takes one");
    spec.kind = AttachmentKind::kTranslation;
    return spec;
  }
  spec.kind = AttachmentKind::kRotation;
  for (const char* key : {"joint_axis", "joint_center"})
    if (!a[key]) r.fail(a, "'" + p + "." + key + "' is required with motion: rotation");
  spec.joint_axis = read_vector(r, a, "joint_axis", p, kDirection);
  if (!(spec.joint_axis.norm() > 0))
    r.fail(a["joint_axis"], "'" + p + ".joint_axis' must not be zero");
  spec.joint_axis.normalize();
  spec.joint_center = read_vector(r, a, "joint_center", p, kPoint);
  return spec;
}

}  // namespace

void read_muscle_spec(YamlReader& r, const YAML::Node& root, const std::string& dir,
                      MuscleSpec* spec) {
  const auto resolve = [&](const std::string& f) { return resolve_in(dir, f); };
  const YAML::Node mesh = r.section(root, "mesh", "mesh", {"generate", "refine", "file", "scale"});
  if (mesh && mesh["generate"] && mesh["file"])
    r.fail(mesh, "'mesh' takes either generate or file, not both");
  if (mesh && mesh["generate"]) r.choice(mesh, "generate", "mesh", "fusiform", {"fusiform"});
  r.integer(mesh, "refine", "mesh", &spec->refine);
  if (spec->refine < 1 || spec->refine > 8)
    r.fail(mesh["refine"],
           "'mesh.refine' = " + std::to_string(spec->refine) + ": accepted range is 1..8");
  if (mesh && mesh["file"]) {
    std::string file;
    r.get(mesh, "file", "mesh", &file, "a file name");
    spec->mesh_file = resolve(file);
    if (mesh["refine"]) r.fail(mesh["refine"], "'mesh.refine' applies to a generated mesh only");
  }
  r.number(mesh, "scale", "mesh", &spec->scale);
  if (!(spec->scale > 0 && std::isfinite(spec->scale)))
    r.fail(mesh["scale"], "'mesh.scale' must be > 0 (metres per file unit: 0.001 for mm)");
  const bool generated = spec->mesh_file.empty();

  // Materials by region name; the generator's two regions keep the paper's values unless given.
  const YAML::Node mats = root["materials"];
  if (mats && !mats.IsMap()) r.fail(mats, "'materials' must be a map of region names");
  if (generated) {
    const RegionMaterials paper = paper_materials();
    spec->regions = {{.name = "muscle", .material = paper.muscle, .tissue = Region::kMuscle},
                     {.name = "tendon", .material = paper.tendon, .tissue = Region::kTendon}};
  }
  if (mats) {
    (*spec->lines)["materials"] = mats.Mark().line + 1;
    for (const auto& kv : mats) {
      const std::string name = kv.first.as<std::string>();
      const std::string p = "materials." + name;
      const YAML::Node m = r.section(
          mats, name, p, {"youngs_modulus", "poisson_ratio", "density", "tissue", "model", "box"});
      RegionSpec* region = nullptr;
      for (RegionSpec& s : spec->regions)
        if (s.name == name) region = &s;
      if (!region) {
        if (generated)
          r.fail(kv.first, "unknown region '" + p + "': the generated mesh has muscle and tendon");
        spec->regions.push_back(
            {.name = name, .tissue = name == "tendon" ? Region::kTendon : Region::kMuscle});
        region = &spec->regions.back();
      }
      r.number(m, "youngs_modulus", p, &region->material.youngs_modulus);
      r.number(m, "poisson_ratio", p, &region->material.poisson_ratio);
      r.number(m, "density", p, &region->material.density);
      region->material.model = material_model_from_string(
          r.choice(m, "model", p, to_string(MaterialModel::kCorotational),
                   {to_string(MaterialModel::kCorotational),
                    to_string(MaterialModel::kNearlyIncompressible)}));
      if (m["tissue"])
        region->tissue = r.choice(m, "tissue", p, "muscle", {"muscle", "tendon"}) == "tendon"
                             ? Region::kTendon
                             : Region::kMuscle;
      if (m["box"]) {
        if (generated)
          r.fail(m["box"], "'" + p + ".box': the generated mesh's regions are its own");
        region->box = std::get<BoxSelection>(read_geometry(r, m, p, "box"));
        try {
          validate_selection(*region->box, p + ".box");
        } catch (const std::invalid_argument& e) {
          r.fail(m["box"], e.what());
        }
        (*spec->lines)[p + ".box"] = m["box"].Mark().line + 1;
      }
    }
  }

  // Attachments: the generator names its end sections' surfaces origin and insertion.
  const YAML::Node atts = root["attachments"];
  if (atts && !atts.IsMap()) r.fail(atts, "'attachments' must be a map of attachment names");
  if (!atts) {
    if (!generated)
      r.fail(mesh, "a mesh file needs 'attachments' with at least origin and insertion");
    for (const char* end : {"origin", "insertion"}) {
      AttachmentSpec a;
      a.name = a.surface = end;
      spec->attachments.push_back(a);
    }
  } else {
    (*spec->lines)["attachments"] = atts.Mark().line + 1;
    spec->attachments.push_back(read_attachment(r, atts, "origin"));
    spec->attachments.push_back(read_attachment(r, atts, "insertion"));
    for (const auto& kv : atts) {
      const std::string name = kv.first.as<std::string>();
      if (name != "origin" && name != "insertion")
        spec->attachments.push_back(read_attachment(r, atts, name));
    }
  }

  // The fiber layout (the section's Hill keys are the config's).
  const YAML::Node fiber = root["fiber"];
  if (fiber && !fiber.IsMap()) r.fail(fiber, "'fiber' must be a map of keys");
  spec->fiber_source = generated ? FiberSource::kGenerator : FiberSource::kLaplace;
  if (fiber && fiber["source"]) {
    const std::string s =
        r.choice(fiber, "source", "fiber", "laplace", {"generator", "laplace", "file", "constant"});
    spec->fiber_source = s == "generator" ? FiberSource::kGenerator
                         : s == "laplace" ? FiberSource::kLaplace
                         : s == "file"    ? FiberSource::kFile
                                          : FiberSource::kConstant;
    if (spec->fiber_source == FiberSource::kGenerator && !generated)
      r.fail(fiber["source"],
             "'fiber.source' = 'generator' needs mesh.generate (a mesh file "
             "takes laplace, file or constant)");
  }
  r.integer(fiber, "count", "fiber", &spec->fiber_count);
  if (spec->fiber_count < 1 || spec->fiber_count > kMaxFibers)
    r.fail(fiber["count"], "'fiber.count' = " + std::to_string(spec->fiber_count) +
                               ": accepted 1.." + std::to_string(kMaxFibers));
  r.integer(fiber, "elements", "fiber", &spec->fiber_elements);
  if (spec->fiber_elements < 1 || spec->fiber_elements > kMaxFiberElements)
    r.fail(fiber["elements"], "'fiber.elements' = " + std::to_string(spec->fiber_elements) +
                                  ": accepted 1.." + std::to_string(kMaxFiberElements));
  if (fiber && fiber["file"]) {
    std::string f;
    r.get(fiber, "file", "fiber", &f, "a file name");
    spec->fiber_file = resolve(f);
  }
  if (spec->fiber_source == FiberSource::kFile && spec->fiber_file.empty())
    r.fail(fiber, "'fiber.source' = 'file' needs 'fiber.file'");
  if (fiber && fiber["direction"]) {
    spec->fiber_direction = read_vector(r, fiber, "direction", "fiber", kDirection);
    if (!(spec->fiber_direction.norm() > 0))
      r.fail(fiber["direction"], "'fiber.direction' must not be zero");
  }
}

}  // namespace myofem::io
