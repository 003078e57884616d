// `myofemd synth-emg`: the generator of the bundled sample recording.

#include <CLI/CLI.hpp>
#include <iostream>

#include "formats/emg_recording.hpp"
#include "formats/synthetic_emg.hpp"
#include "myofemd/commands.hpp"

namespace myofem::cli {

void add_synth_emg_command(CLI::App& app) {
  auto p = std::make_shared<io::SyntheticEmgParams>();
  auto out = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "synth-emg",
      "Write a synthetic surface-EMG recording (CSV): 20-450 Hz Gaussian noise modulated by four "
      "bursts of contraction, 50 Hz powerline interference, a noise floor; seeded");
  c->add_option("--out", *out, "Output .csv")->required();
  c->add_option("--duration", p->duration_s, "Length of the recording (s)")->capture_default_str();
  c->add_option("--rate", p->sample_rate_hz, "Sample rate (Hz)")->capture_default_str();
  c->add_option("--seed", p->seed, "Random seed")->capture_default_str();
  c->callback([p, out] {
    const io::EmgRecording rec = io::synthesize_emg(*p);
    io::write_emg_csv(*out, rec);
    std::cout << "wrote " << *out << ": " << rec.sample_count() << " samples at "
              << rec.sample_rate_hz << " Hz\n";
  });
}

}  // namespace myofem::cli
