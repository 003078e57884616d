// myofemd: the myofem simulation program.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "common/build_info.hpp"
#include "myofemd/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"myofemd: real-time volumetric muscle simulation (corotational FEM + Hill fibers)"};
  app.set_version_flag("--version", myofem::version_text("myofemd"));
  app.require_subcommand(1);
  myofem::cli::add_mesh_command(app);
  myofem::cli::add_contract_command(app);
  myofem::cli::add_simulate_command(app);
  myofem::cli::add_synth_emg_command(app);
  myofem::cli::add_fibers_command(app);
  myofem::cli::add_paper_command(app);
  myofem::cli::add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "myofemd: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
