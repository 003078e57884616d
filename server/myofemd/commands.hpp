#pragma once
// Subcommands of myofemd. Each registers its options on the CLI app and runs when chosen.

#include <CLI/App.hpp>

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

}  // namespace myofem::cli
