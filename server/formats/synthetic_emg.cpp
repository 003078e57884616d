#include "formats/synthetic_emg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "emg/filter_design.hpp"

namespace myofem::io {

double burst_profile(const SyntheticEmgParams& p, const std::vector<EmgBurst>& bursts, double t) {
  double a = 0;
  for (const EmgBurst& b : bursts) {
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

double activation_profile(const SyntheticEmgParams& p, double t, int channel) {
  const double pi = std::numbers::pi;
  switch (p.profile) {
    case EmgProfile::kBursts:
      return burst_profile(p, p.bursts, t);
    case EmgProfile::kAgonistAntagonist: {
      const double agonist = burst_profile(p, p.bursts, t);
      const double antagonist = burst_profile(p, p.antagonist_bursts, t);
      return channel % 2 == 0 ? std::max(agonist, p.co_activation * antagonist)
                              : std::max(antagonist, p.co_activation * agonist);
    }
    case EmgProfile::kRamp: {
      const double half = 0.5 * p.duration_s;
      return p.level * std::clamp(t < half ? t / half : (p.duration_s - t) / half, 0.0, 1.0);
    }
    case EmgProfile::kSine:
      return p.level * (0.5 - 0.5 * std::cos(2 * pi * p.sine_hz * t));
    case EmgProfile::kPlateau: {
      const double edge = std::min(1.0, t / p.edge_s);
      return p.level * (0.5 - 0.5 * std::cos(pi * edge));
    }
  }
  return 0;
}

EmgRecording synthesize_emg(const SyntheticEmgParams& p) {
  if (!(p.duration_s > 0)) throw std::invalid_argument("synthetic emg: duration must be > 0 s");
  if (!(p.sample_rate_hz >= 1000))
    throw std::invalid_argument("synthetic emg: sample rate must be >= 1000 Hz");
  if (!(p.level >= 0 && p.level <= 1))
    throw std::invalid_argument("synthetic emg: level must be in [0, 1] (fraction of MVC)");
  if (p.channels < 1 || p.channels > 64)
    throw std::invalid_argument("synthetic emg: channels must be 1..64");
  if (p.profile == EmgProfile::kAgonistAntagonist && p.channels < 2)
    throw std::invalid_argument(
        "synthetic emg: the agonist-antagonist profile needs 2 channels or more (agonist, "
        "antagonist)");
  if (!(p.artifacts_per_min >= 0))
    throw std::invalid_argument("synthetic emg: artifacts per minute must be >= 0");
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
  const size_t n = static_cast<size_t>(std::lround(p.duration_s * p.sample_rate_hz));
  const int nc = p.channels;
  for (int c = 0; c < nc; ++c)
    rec.channels.push_back(nc == 1 ? "emg" : "emg" + std::to_string(c + 1));
  rec.data.assign(nc, std::vector<double>(n));
  // Channel 0 draws from `rng` exactly as the one-channel generator always has (the bundled
  // recording); further channels and the artefacts have their own seeded generators.
  std::vector<std::mt19937_64> extra;
  std::vector<SosFilter> hps, lps;
  for (int c = 1; c < nc; ++c) {
    extra.emplace_back(p.seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(c));
    hps.push_back(butterworth(FilterBand::kHighPass, 4, 20, p.sample_rate_hz));
    lps.push_back(butterworth(FilterBand::kLowPass, 4, 450, p.sample_rate_hz));
  }
  const auto gauss_of = [](std::mt19937_64& g) {
    const auto u = [&] { return ((g() >> 11) + 0.5) * 0x1.0p-53; };
    return std::sqrt(-2 * std::log(u())) * std::cos(2 * std::numbers::pi * u());
  };
  std::vector<double> artifact(n, 0.0);
  if (p.artifacts_per_min > 0) {
    std::mt19937_64 ar(p.seed ^ 0xA57EFAC7ull);
    const auto u = [&] { return ((ar() >> 11) + 0.5) * 0x1.0p-53; };
    const double rate = p.artifacts_per_min / 60.0;  // 1/s
    for (double t = -std::log(u()) / rate; t < p.duration_s; t += -std::log(u()) / rate) {
      const double sign = u() < 0.5 ? -1 : 1;
      const size_t i0 = static_cast<size_t>(t * p.sample_rate_hz);
      for (size_t i = i0; i < n && i < i0 + static_cast<size_t>(0.6 * p.sample_rate_hz); ++i) {
        const double dt = (i - i0) / p.sample_rate_hz;
        artifact[i] +=
            sign * p.artifact_v * std::exp(-dt / 0.15) * std::sin(2 * std::numbers::pi * 3 * dt);
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const double t = i / p.sample_rate_hz;
    const double a = activation_profile(p, t, 0);
    const double hum = p.powerline_v * std::sin(2 * std::numbers::pi * p.powerline_hz * t);
    const double band = gain * lp.step(hp.step(gauss()));
    rec.data[0][i] = a * p.mvc_rms_v * band + p.noise_floor_v * gauss() + hum + artifact[i];
    for (int c = 1; c < nc; ++c) {
      std::mt19937_64& g = extra[c - 1];
      const double b = gain * lps[c - 1].step(hps[c - 1].step(gauss_of(g)));
      const double ac =
          p.profile == EmgProfile::kAgonistAntagonist ? activation_profile(p, t, c) : a;
      rec.data[c][i] = ac * p.mvc_rms_v * b + p.noise_floor_v * gauss_of(g) + hum + artifact[i];
    }
  }
  return rec;
}

}  // namespace myofem::io
