#include "setup/muscle_loader.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "fiber/cross_section_seeds.hpp"
#include "fiber/fiber_tracer.hpp"
#include "formats/fiber_file.hpp"
#include "formats/gmsh_mesh.hpp"
#include "formats/tetgen_mesh.hpp"
#include "formats/vtu_mesh.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "mesh/labelled_mesh.hpp"
#include "mesh/node_selection.hpp"
#include "mesh/surface_extraction.hpp"
#include "mesh/tet_locator.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem::io {
namespace {

// The sizes a muscle can have (m, bounding-box diagonal): a scale that puts it outside is a
// units mistake (mm read as m, or the reverse).
constexpr double kMinMuscleSize = 1e-3;
constexpr double kMaxMuscleSize = 2.0;

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

LabelledMesh read_mesh(const MuscleSpec& spec) {
  namespace fs = std::filesystem;
  const fs::path p(spec.mesh_file);
  const std::string ext = p.extension().string();
  if (ext == ".msh") return read_gmsh_labelled(spec.mesh_file);
  if (ext == ".vtu") return read_vtu(spec.mesh_file);
  if (ext == ".node" || ext == ".ele") {
    const std::string base = (p.parent_path() / p.stem()).string();
    LabelledMesh l;
    l.mesh = read_tetgen(base);
    l.volume_groups = {"muscle", "tendon"};  // TetGen's region attributes 1 and 2
    for (Region r : l.mesh.region) l.group_of_tet.push_back(r == Region::kTendon ? 1 : 0);
    return l;
  }
  throw std::invalid_argument(
      "mesh.file = " + spec.mesh_file + ": unknown mesh format '" + ext +
      "' (accepted: .msh Gmsh 2.2/4.1 ASCII, .node/.ele TetGen, .vtu VTK XML ASCII)");
}

// Region per tet from the volume groups; tets in no group (or a group no material names) take
// "default"; then a region with a box (in the file's units: scaled) takes the tets whose
// centroid lies in it, the config's later boxes over its earlier ones.
void assign_regions(const MuscleSpec& spec, const LabelledMesh& l, MuscleDefinition* d) {
  d->regions.clear();
  for (const RegionSpec& r : spec.regions)
    d->regions.push_back({.name = r.name, .material = r.material, .tissue = r.tissue});
  for (size_t k = 0; k < d->regions.size(); ++k) {
    const MaterialRegion& r = d->regions[k];
    if (r.name == "default" || spec.regions[k].box) continue;
    bool found = false;
    for (const auto& g : l.volume_groups) found |= g == r.name;
    if (!found)
      throw std::invalid_argument("materials." + r.name + ": the mesh has no volume group '" +
                                  r.name + "' (its groups: " + join(l.volume_groups) +
                                  "; 'default' names the tets in none)");
  }
  std::vector<int> region_of_group(l.volume_groups.size(), -1);
  for (size_t g = 0; g < l.volume_groups.size(); ++g)
    for (size_t r = 0; r < d->regions.size(); ++r)
      if (d->regions[r].name == l.volume_groups[g]) region_of_group[g] = static_cast<int>(r);
  int default_region = -1;
  d->region_of_tet.resize(l.mesh.tets.size());
  for (size_t e = 0; e < l.mesh.tets.size(); ++e) {
    const int g = l.group_of_tet[e];
    int r = g >= 0 ? region_of_group[g] : -1;
    if (r < 0) {
      if (g >= 0 && l.volume_groups[g] == "tendon")
        throw std::invalid_argument(
            "materials: the mesh's volume group 'tendon' has no "
            "material (add materials.tendon)");
      if (default_region < 0) {
        for (size_t k = 0; k < d->regions.size(); ++k)
          if (d->regions[k].name == "default") default_region = static_cast<int>(k);
        if (default_region < 0) {
          d->regions.push_back({.name = "default"});  // Material{}: passive muscle, 1 MPa
          default_region = static_cast<int>(d->regions.size()) - 1;
        }
      }
      r = default_region;
    }
    d->region_of_tet[e] = r;
  }
  for (size_t k = 0; k < spec.regions.size(); ++k) {
    if (!spec.regions[k].box) continue;
    const Eigen::Vector3d lo = spec.scale * spec.regions[k].box->min;
    const Eigen::Vector3d hi = spec.scale * spec.regions[k].box->max;
    int taken = 0;
    for (size_t e = 0; e < l.mesh.tets.size(); ++e) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int n : l.mesh.tets[e]) c += l.mesh.rest.col(n) / 4.0;
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
        d->region_of_tet[e] = static_cast<int>(k);
        ++taken;
      }
    }
    if (taken == 0)
      throw std::invalid_argument("materials." + spec.regions[k].name +
                                  ".box: holds no tetrahedron's centroid");
  }
  for (size_t e = 0; e < l.mesh.tets.size(); ++e)
    d->mesh.region[e] = d->regions[d->region_of_tet[e]].tissue;
}

std::vector<int> select_attachment(const AttachmentSpec& a, const LabelledMesh& l,
                                   const std::vector<int>& surface_nodes, double scale,
                                   const MuscleSpec& spec) {
  const std::string key = "attachments." + a.name;
  std::vector<int> nodes;
  if (!a.surface.empty()) {
    const auto it = l.surface_groups.find(a.surface);
    if (it == l.surface_groups.end()) {
      std::vector<std::string> names;
      for (const auto& [n, unused] : l.surface_groups) names.push_back(n);
      throw std::invalid_argument(key + ": the mesh has no surface group '" + a.surface +
                                  "' (its groups: " + join(names) + ")");
    }
    nodes = it->second;
  } else {
    // The selection is in the file's units: scale it with the mesh.
    NodeSelection s = *a.geometry;
    if (auto* p = std::get_if<PlaneSelection>(&s)) {
      p->point *= scale;
      p->distance *= scale;
    } else if (auto* b = std::get_if<BoxSelection>(&s)) {
      b->min *= scale;
      b->max *= scale;
    } else if (auto* c = std::get_if<SphereSelection>(&s)) {
      c->centre *= scale;
      c->radius *= scale;
    }
    nodes = select_nodes(l.mesh, surface_nodes, s);
  }
  if (nodes.empty())
    throw std::invalid_argument(key + ": selects no surface node of " +
                                (spec.mesh_file.empty() ? "the mesh" : spec.mesh_file));
  return nodes;
}

void trace(const MuscleSpec& spec, const Surface& surface, LoadedMuscle* out) {
  MuscleDefinition& d = out->definition;
  out->field =
      spec.fiber_source == FiberSource::kConstant
          ? constant_fiber_field(d.mesh, spec.fiber_direction)
          : solve_laplace_fiber_field(d.mesh, surface, d.origin().nodes, d.insertion().nodes);
  std::vector<char> contractile(d.mesh.tets.size());
  for (size_t e = 0; e < contractile.size(); ++e)
    contractile[e] = d.mesh.region[e] == Region::kMuscle;
  out->seed_level = widest_cross_section_level(d.mesh, out->field->potential, contractile);
  const CrossSectionSeeds seeds = seed_cross_section(d.mesh, out->field->potential, contractile,
                                                     out->seed_level, spec.fiber_count);
  const TetLocator locator(d.mesh);
  const FiberTraceDomain domain{.mesh = &d.mesh,
                                .locator = &locator,
                                .field = &*out->field,
                                .contractile_tet = &contractile,
                                .origin = &d.origin().nodes,
                                .insertion = &d.insertion().nodes};
  d.fibers.lines = trace_fibers(domain, seeds.points, {.elements = spec.fiber_elements});
  d.fibers.force_share.clear();
  for (double a : seeds.area) d.fibers.force_share.push_back(a / seeds.total_area);
  out->seed_area = seeds.area;
}

// Warnings for a mesh past MeshQualityLimits (the host logs them).
std::vector<std::string> quality_warnings(const MeshQuality& q, const std::string& source) {
  const MeshQualityLimits limits;
  std::vector<std::string> out;
  if (q.worst_aspect_ratio > limits.max_aspect_ratio) {
    std::ostringstream w;
    w << source << ": tetrahedron " << q.worst_aspect_tet << " has aspect ratio "
      << q.worst_aspect_ratio << " (warning past " << limits.max_aspect_ratio
      << ": slivers stiffen the system and slow the solver)";
    out.push_back(w.str());
  }
  if (q.min_dihedral_deg < limits.min_dihedral_deg) {
    std::ostringstream w;
    w << source << ": tetrahedron " << q.min_dihedral_tet << " has a dihedral angle of "
      << q.min_dihedral_deg << " degrees (warning below " << limits.min_dihedral_deg << ")";
    out.push_back(w.str());
  }
  return out;
}

// Every point of fibers read from a file lies in the mesh (else the embedding fails later,
// naming neither the file nor the key).
void check_inside(const TetMesh& mesh, const FiberLayout& fibers, const std::string& file) {
  const TetLocator locator(mesh);
  for (size_t f = 0; f < fibers.lines.size(); ++f)
    for (size_t i = 0; i < fibers.lines[f].size(); ++i) {
      const Eigen::Vector3d& x = fibers.lines[f][i];
      if (locator.locate(x, 1e-9).tet >= 0) continue;
      std::ostringstream s;
      s << "fiber.file: " << file << ": fiber " << f << " point " << i << " (" << x[0] << ", "
        << x[1] << ", " << x[2] << " m after mesh.scale) lies outside the mesh";
      throw std::invalid_argument(s.str());
    }
}

}  // namespace

LoadedMuscle load_muscle(const RunConfig& cfg, const std::string& name) {
  const MuscleSpec& spec = cfg.muscle;
  LoadedMuscle out;
  MuscleDefinition& d = out.definition;
  d.name = name;
  try {
    const bool generated = spec.mesh_file.empty();
    std::optional<FusiformMuscle> fusiform;  // the generator's, for its fibers
    LabelledMesh l;
    if (generated) {
      fusiform = make_fusiform_muscle(FusiformParams{}.refined(spec.refine));
      l = labelled_fusiform(*fusiform);
      out.mesh_source = "fusiform generator, refine " + std::to_string(spec.refine);
    } else {
      l = read_mesh(spec);
      out.mesh_source = spec.mesh_file;
    }
    if (spec.scale != 1.0) l.mesh.rest *= spec.scale;
    const double size =
        (l.mesh.rest.rowwise().maxCoeff() - l.mesh.rest.rowwise().minCoeff()).norm();
    if (!(size >= kMinMuscleSize && size <= kMaxMuscleSize)) {
      std::ostringstream s;
      s << "mesh.scale = " << spec.scale << ": the muscle would measure " << size
        << " m corner to corner (accepted: " << kMinMuscleSize << " to " << kMaxMuscleSize
        << " m; a mesh in mm takes mesh.scale: 0.001)";
      throw std::invalid_argument(s.str());
    }
    d.mesh = l.mesh;
    assign_regions(spec, l, &d);
    validate_mesh(d.mesh, out.mesh_source);
    validate_one_piece(d.mesh, out.mesh_source);
    out.quality = mesh_quality(d.mesh);
    out.warnings = quality_warnings(out.quality, out.mesh_source);

    const Surface surface = extract_surface(d.mesh);
    for (const AttachmentSpec& a : spec.attachments)
      d.attachments.push_back(
          {.name = a.name,
           .nodes = select_attachment(a, l, surface.node_of_vertex, spec.scale, spec),
           .kind = a.kind,
           .joint_axis = a.joint_axis,
           .joint_center = spec.scale * a.joint_center,
           .tendon = {.stiffness = a.tendon_stiffness,
                      .anchor = spec.scale * a.tendon_to.value_or(Eigen::Vector3d::Zero())}});
    validate_attachments(d);
    // The generator's axis is exactly +z; elsewhere the line joins the attachments' centroids.
    const auto& given = spec.attachments[1].line_of_action;
    d.line_of_action = given ? Eigen::Vector3d(given->normalized())
                       : generated
                           ? Eigen::Vector3d::UnitZ()
                           : centroid_direction(d.mesh, d.origin().nodes, d.insertion().nodes);
    switch (spec.fiber_source) {
      case FiberSource::kGenerator:
        d.fibers.lines = paper_fibers(*fusiform);  // the spec refuses it without mesh.generate
        break;
      case FiberSource::kFile:
        d.fibers = read_fiber_csv(spec.fiber_file, spec.scale);
        check_inside(d.mesh, d.fibers, spec.fiber_file);
        break;
      case FiberSource::kLaplace:
      case FiberSource::kConstant:
        try {
          trace(spec, surface, &out);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("fiber.source: ") + e.what());
        }
        break;
    }
    validate_muscle_definition(d);
  } catch (const std::invalid_argument& e) {
    cfg.fail(e);
  }
  return out;
}

}  // namespace myofem::io
