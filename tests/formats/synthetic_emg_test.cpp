// myofem-synth's generator and the EDF writer, read back through libbiosig (a real reader).

#include "formats/synthetic_emg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/emg_recording.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path d =
      test::test_temp_dir("myofem_synth_test");  // one per test: ctest runs them side by side
  return d / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double rms(const std::vector<double>& x, size_t begin, size_t end) {
  double s = 0;
  for (size_t i = begin; i < end; ++i) s += x[i] * x[i];
  return std::sqrt(s / static_cast<double>(end - begin));
}

TEST(SyntheticEmg, DefaultsRegenerateTheBundledRecordingByteForByte) {
  write_emg_csv(temp("bundled.csv").string(), synthesize_emg({}));
  EXPECT_EQ(slurp(temp("bundled.csv")),
            slurp(std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv"));
}

TEST(SyntheticEmg, ProfilesShapeTheAmplitude) {
  SyntheticEmgParams p;
  p.duration_s = 10;
  p.powerline_v = 0;
  p.profile = EmgProfile::kRamp;
  p.level = 0.8;
  const EmgRecording ramp = synthesize_emg(p);
  const double fs = p.sample_rate_hz;
  // RMS follows level * mvc_rms: 0.8 mV at the middle, small at the ends (0.5 s windows).
  EXPECT_NEAR(rms(ramp.data[0], 4.75 * fs, 5.25 * fs), 0.8e-3, 0.08e-3);
  EXPECT_LT(rms(ramp.data[0], 0, 0.5 * fs), 0.1e-3);
  p.profile = EmgProfile::kPlateau;
  p.level = 1.0;
  const EmgRecording plateau = synthesize_emg(p);
  EXPECT_NEAR(rms(plateau.data[0], 2 * fs, 10 * fs), 1e-3, 0.03e-3);
  p.profile = EmgProfile::kSine;
  p.sine_hz = 0.5;  // peaks at 1, 3, 5 ... s; zero at 0, 2, 4 ... s
  const EmgRecording sine = synthesize_emg(p);
  EXPECT_GT(rms(sine.data[0], 2.9 * fs, 3.1 * fs), 5 * rms(sine.data[0], 3.9 * fs, 4.1 * fs));
}

TEST(SyntheticEmg, AgonistAndAntagonistAlternateAndCoActivate) {
  SyntheticEmgParams p;
  p.profile = EmgProfile::kAgonistAntagonist;
  p.channels = 2;
  p.powerline_v = 0;
  const EmgRecording r = synthesize_emg(p);
  const double fs = p.sample_rate_hz;
  const auto window = [&](int c, double t) { return rms(r.data[c], t * fs, (t + 0.4) * fs); };
  // 8.6-9.0 s: the agonist at full strength (its 7.5-10.5 s burst), the antagonist co-active at
  // 0.15 of it; 13.4-13.8 s: the antagonist's 0.7 burst, the agonist co-active at 0.15 of it.
  EXPECT_NEAR(window(0, 8.6), 1e-3, 0.1e-3);
  EXPECT_NEAR(window(1, 8.6), 0.15e-3, 0.03e-3);
  EXPECT_NEAR(window(1, 13.4), 0.7e-3, 0.07e-3);
  EXPECT_NEAR(window(0, 13.4), 0.15 * 0.7e-3, 0.03e-3);
  // Channel 0 is the one-channel generator's draw, its profile the agonist's.
  SyntheticEmgParams one = p;
  one.channels = 1;
  one.profile = EmgProfile::kBursts;
  const EmgRecording alone = synthesize_emg(one);
  EXPECT_EQ(r.data[0][static_cast<size_t>(5.0 * fs)], alone.data[0][static_cast<size_t>(5.0 * fs)]);
  p.channels = 1;
  EXPECT_THROW(synthesize_emg(p), std::invalid_argument);
}

TEST(SyntheticEmg, ChannelsAreIndependentAndArtefactsAreSeeded) {
  SyntheticEmgParams p;
  p.duration_s = 4;
  p.channels = 3;
  p.profile = EmgProfile::kPlateau;
  const EmgRecording a = synthesize_emg(p);
  ASSERT_EQ(a.channels, (std::vector<std::string>{"emg1", "emg2", "emg3"}));
  double dot = 0, n0 = 0, n1 = 0;
  for (size_t i = 0; i < a.sample_count(); ++i) {
    dot += a.data[0][i] * a.data[1][i];
    n0 += a.data[0][i] * a.data[0][i];
    n1 += a.data[1][i] * a.data[1][i];
  }
  EXPECT_LT(std::abs(dot / std::sqrt(n0 * n1)), 0.1);  // independent noise
  p.artifacts_per_min = 60;
  p.profile = EmgProfile::kBursts;  // quiet until 1 s: artefacts stand out
  const EmgRecording b = synthesize_emg(p), c = synthesize_emg(p);
  EXPECT_EQ(b.data, c.data);
  double peak = 0;
  for (double x : b.data[0]) peak = std::max(peak, std::abs(x));
  EXPECT_GT(peak, 1e-3);  // a 2 mV artefact somewhere in 4 s at one per second
}

TEST(SyntheticEmg, EdfWrittenReadsBackThroughBiosigWithinOneQuantisationStep) {
  SyntheticEmgParams p;
  p.duration_s = 3;
  p.channels = 2;
  const EmgRecording a = synthesize_emg(p);
  write_emg_edf(temp("synth.edf").string(), a);
  const EmgRecording b = read_emg(temp("synth.edf").string());
  ASSERT_EQ(b.data.size(), 2u);
  EXPECT_EQ(b.sample_rate_hz, 2000);
  ASSERT_EQ(b.sample_count(), a.sample_count());
  EXPECT_EQ(b.channels[0], "emg1");
  for (int c = 0; c < 2; ++c) {
    double peak = 0, worst = 0;
    for (double x : a.data[c]) peak = std::max(peak, std::abs(x));
    for (size_t i = 0; i < a.sample_count(); ++i)
      worst = std::max(worst, std::abs(a.data[c][i] - b.data[c][i]));
    EXPECT_LE(worst, 1.02 * peak / 32767) << "channel " << c;  // V; one step, header rounding
  }
  EmgRecording odd;
  odd.sample_rate_hz = 2000.5;  // not a whole number of samples per 1 s record
  odd.channels = {"x"};
  odd.data = {{1.0}};
  EXPECT_THROW(write_emg_edf(temp("bad.edf").string(), odd), std::runtime_error);
}

}  // namespace
}  // namespace myofem::io
