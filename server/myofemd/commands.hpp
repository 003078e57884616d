#pragma once
// Subcommands of myofemd. Each registers its options on the CLI app and runs when chosen.

#include <CLI/App.hpp>
#include <filesystem>

#include "formats/emg_recording.hpp"
#include "setup/simulation_config.hpp"

namespace myofem::cli {

/// `myofemd mesh fusiform [--refine K] --out FILE`: writes the paper's muscle mesh.
void add_mesh_command(CLI::App& app);

/// `myofemd contract --out DIR`: the paper's muscle, both ends fixed, contracted along its 61
/// fiber lines by a ramped activation, written as a ParaView series.
void add_contract_command(CLI::App& app);

/// `myofemd simulate --config FILE --emg FILE --out DIR [--channel NAME]`.
void add_simulate_command(CLI::App& app);

/// `myofemd synth-emg --out FILE [--duration S] [--rate HZ] [--seed N]`.
void add_synth_emg_command(CLI::App& app);

/// `myofemd fibers --config FILE --out DIR`: the muscle's fibers and fiber field for ParaView.
void add_fibers_command(CLI::App& app);

/// `myofemd paper --out DIR`: the paper's figures.
void add_paper_command(CLI::App& app);

/// `myofemd run --config FILE`: the real-time DDS daemon.
void add_run_command(CLI::App& app);

/// Fig. 6: the recording through the 3D model and the 1D Hill model; each force normalised by
/// its peak. Writes fig6.csv and fig6.png into *dir when given.
struct Figure6 {
  double correlation = 0, rms_difference = 0;   ///< of the normalised forces (unitless)
  double peak_force_3d = 0, peak_force_1d = 0;  ///< N
};
Figure6 figure6(const io::RunConfig& config, const io::EmgRecording& rec,
                const std::filesystem::path* dir);

}  // namespace myofem::cli
