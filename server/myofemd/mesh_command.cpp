#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "formats/gmsh_mesh.hpp"
#include "formats/vtk_writer.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "mesh/labelled_mesh.hpp"
#include "myofemd/commands.hpp"

namespace myofem::cli {

void add_mesh_command(CLI::App& app) {
  auto* mesh = app.add_subcommand("mesh", "Generate a mesh");
  mesh->require_subcommand(1);
  auto* fusiform = mesh->add_subcommand("fusiform", "The paper's fusiform muscle with tendons");
  struct Options {
    int refine = 1;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  fusiform
      ->add_option("--refine", opt->refine,
                   "Multiply rings, sectors and segments by K (1: the paper's 7128 tets)")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  fusiform->add_option("--out", opt->out, "Output file: .msh (Gmsh 2.2 ASCII) or .vtu")->required();
  fusiform->callback([opt] {
    const FusiformMuscle m = make_fusiform_muscle(FusiformParams{}.refined(opt->refine));
    const std::string ext = std::filesystem::path(opt->out).extension().string();
    if (ext == ".msh") {
      // Named as a muscle config reads them: volumes muscle and tendon, surfaces origin and
      // insertion (the end sections).
      io::write_gmsh_labelled(opt->out, labelled_fusiform(m), m.mesh.rest);
    } else if (ext == ".vtu") {
      io::write_vtu_volume(opt->out, m.mesh, m.mesh.rest);
    } else {
      throw std::invalid_argument("--out " + opt->out +
                                  ": unknown extension, accepted are .msh and .vtu");
    }
    std::cout << "wrote " << opt->out << ": " << m.mesh.node_count() << " nodes, "
              << m.mesh.tet_count() << " tetrahedra"
              << (ext == ".msh" ? "; physical volumes muscle, tendon; surfaces origin, insertion"
                                : "")
              << "\n";
  });
}

}  // namespace myofem::cli
