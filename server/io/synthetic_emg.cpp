#include "io/synthetic_emg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "emg/filter_design.hpp"

namespace myofem::io {

double burst_profile(const SyntheticEmgParams& p, double t) {
  double a = 0;
  for (const EmgBurst& b : p.bursts) {
    double w = 0;
    if (t >= b.start_s && t <= b.end_s) {
      const double rise = (t - b.start_s) / p.edge_s, fall = (b.end_s - t) / p.edge_s;
      const double edge = std::min({1.0, rise, fall});
      w = 0.5 - 0.5 * std::cos(std::numbers::pi * edge);
    }
    a = std::max(a, b.level * w);
  }
  return a;
}

EmgRecording synthesize_emg(const SyntheticEmgParams& p) {
  if (!(p.duration_s > 0)) throw std::invalid_argument("synthetic emg: duration must be > 0 s");
  if (!(p.sample_rate_hz >= 1000))
    throw std::invalid_argument("synthetic emg: sample rate must be >= 1000 Hz");
  // std::mt19937_64's output sequence is fixed by the standard; the normal deviates are made
  // here (Box-Muller) so that no library-specific distribution enters.
  std::mt19937_64 rng(p.seed);
  auto uniform = [&] { return ((rng() >> 11) + 0.5) * 0x1.0p-53; };
  auto gauss = [&] {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(2 * std::numbers::pi * uniform());
  };
  SosFilter hp = butterworth(FilterBand::kHighPass, 4, 20, p.sample_rate_hz);
  SosFilter lp = butterworth(FilterBand::kLowPass, 4, 450, p.sample_rate_hz);
  // Unit-variance white noise through the band keeps a fraction of its power: measure the gain
  // on a warm-up stretch so that full activation has RMS mvc_rms_v.
  double power = 0;
  const int warm = static_cast<int>(2 * p.sample_rate_hz);
  for (int i = 0; i < warm; ++i) {
    const double y = lp.step(hp.step(gauss()));
    power += y * y;
  }
  const double gain = 1 / std::sqrt(power / warm);
  EmgRecording rec;
  rec.source = "synthetic";
  rec.sample_rate_hz = p.sample_rate_hz;
  rec.channels = {"emg"};
  const size_t n = static_cast<size_t>(std::lround(p.duration_s * p.sample_rate_hz));
  rec.data.assign(1, std::vector<double>(n));
  for (size_t i = 0; i < n; ++i) {
    const double t = i / p.sample_rate_hz;
    const double band = gain * lp.step(hp.step(gauss()));
    rec.data[0][i] = burst_profile(p, t) * p.mvc_rms_v * band + p.noise_floor_v * gauss() +
                     p.powerline_v * std::sin(2 * std::numbers::pi * p.powerline_hz * t);
  }
  return rec;
}

}  // namespace myofem::io
