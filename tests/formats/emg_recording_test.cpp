#include "formats/emg_recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "formats/synthetic_emg.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path d =
      test::test_temp_dir("myofem_emg_test");  // one per test: ctest runs them side by side
  return d / name;
}

std::string error_of(const std::string& path) {
  try {
    read_emg(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(EmgRecording, ReadsTheBundledRealRecordingInCsvAndEdfAlike) {
  const std::string dir = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/";
  const EmgRecording csv = read_emg(dir + "biosppy_emg_1.csv");
  const EmgRecording edf = read_emg(dir + "biosppy_emg_1.edf");
  EXPECT_NEAR(csv.sample_rate_hz, 1000.0, 1e-6);
  EXPECT_NEAR(edf.sample_rate_hz, 1000.0, 1e-9);
  EXPECT_EQ(csv.channels, std::vector<std::string>{"ch1"});
  ASSERT_EQ(csv.sample_count(), 63880u);
  ASSERT_EQ(edf.sample_count(), 63000u);  // whole 1 s records only
  for (size_t i = 0; i < edf.sample_count(); ++i) ASSERT_EQ(edf.data[0][i], csv.data[0][i]) << i;
}

TEST(EmgRecording, AFileInAdcCountsBecomesVoltsByItsFactorAndOnlyThen) {
  const std::string dir = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/";
  EmgRecording edf = read_emg(dir + "biosppy_emg_1.edf");
  EXPECT_EQ(edf.units, std::vector<std::string>{"adu"});  // its header's physical dimension
  EXPECT_EQ(channels_not_in_volts(edf), "1 'EMG' in 'adu'");
  const std::vector<double> counts = edf.data[0];
  to_volts(&edf, 7.985e-7);
  EXPECT_EQ(edf.units, std::vector<std::string>{"V"});
  EXPECT_EQ(channels_not_in_volts(edf), "");
  for (size_t i = 0; i < counts.size(); i += 997) ASSERT_EQ(edf.data[0][i], counts[i] * 7.985e-7);
  // Twice would be a unit error: refused, as is a file that says it is in volts.
  EXPECT_THROW(to_volts(&edf, 7.985e-7), std::runtime_error);
  // A CSV states no unit: the factor applies; one that makes counts of 2000 beyond 10 V does not.
  EmgRecording csv = read_emg(dir + "biosppy_emg_1.csv");
  EXPECT_EQ(channels_not_in_volts(csv), "1 'ch1' in an unstated unit");
  try {
    to_volts(&csv, 0.01);
    ADD_FAILURE() << "20 V accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("biosppy_emg_1.csv: channel 1 'ch1', sample 1 is"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("the volts per unit is too large"), std::string::npos)
        << e.what();
  }
  for (double bad : {0.0, -1e-6, 2.0}) EXPECT_THROW(to_volts(&csv, bad), std::runtime_error) << bad;
}

TEST(EmgRecording, CsvRoundTripOfASyntheticRecording) {
  const EmgRecording a = synthesize_emg({.duration_s = 1.0});
  write_emg_csv(temp("synth.csv").string(), a);
  const EmgRecording b = read_emg(temp("synth.csv").string());
  ASSERT_EQ(b.sample_count(), a.sample_count());
  EXPECT_NEAR(b.sample_rate_hz, 2000.0, 1e-6);
  for (size_t i = 0; i < a.sample_count(); ++i)
    ASSERT_NEAR(b.data[0][i], a.data[0][i], 1e-5 * std::abs(a.data[0][i]) + 1e-12);
}

TEST(EmgRecording, SyntheticRecordingIsSeededAndFollowsItsBursts) {
  const EmgRecording a = synthesize_emg({}), b = synthesize_emg({});
  EXPECT_EQ(a.data, b.data);
  const EmgRecording c = synthesize_emg({.seed = 7});
  EXPECT_NE(a.data, c.data);
  // RMS in the plateau of the full burst (8.5-9.5 s) against rest (0-0.8 s).
  auto rms = [&](double t0, double t1) {
    double s = 0;
    int n = 0;
    for (size_t i = size_t(t0 * 2000); i < size_t(t1 * 2000); ++i, ++n)
      s += a.data[0][i] * a.data[0][i];
    return std::sqrt(s / n);
  };
  EXPECT_NEAR(rms(8.5, 9.5), 1e-3, 1e-4);
  EXPECT_LT(rms(0.0, 0.8), 5e-5);
}

TEST(EmgRecording, NanSamplesAreCountedAndZeroed) {
  const EmgRecording r =
      read_emg(write("nan.csv", "time_s,a,b\n0,1,2\n0.001,nan,3\n0.002,4,NaN\n"));
  EXPECT_EQ(r.nan_samples, 2);
  EXPECT_EQ(r.data[0][1], 0.0);
  EXPECT_EQ(r.data[1][2], 0.0);
  EXPECT_EQ(r.channel("b"), 1);
  EXPECT_THROW(r.channel("c"), std::invalid_argument);
}

TEST(EmgRecording, BadCsvFilesGetErrorsNamingFileAndLine) {
  const std::string no_header = write("noheader.csv", "0,1\n0.001,2\n");
  EXPECT_NE(error_of(no_header).find(no_header + ":1: header must be 'time_s,"), std::string::npos);
  const std::string cell = write("cell.csv", "time_s,emg\n0,1\n0.001,abc\n0.002,3\n");
  EXPECT_NE(error_of(cell).find(cell + ":3: cell 2 ('abc', column emg) is not a number"),
            std::string::npos)
      << error_of(cell);
  const std::string back = write("back.csv", "time_s,emg\n0,1\n0.002,2\n0.001,3\n");
  EXPECT_NE(error_of(back).find(":4: time 0.001 s does not increase"), std::string::npos);
  const std::string dup = write("dup.csv", "time_s,emg\n0,1\n0.001,2\n0.001,3\n");
  EXPECT_NE(error_of(dup).find(":4: time"), std::string::npos);
  const std::string count = write("count.csv", "time_s,emg\n0,1\n0.001,2,5\n");
  EXPECT_NE(error_of(count).find(":3: 3 cells, the header has 2"), std::string::npos);
  const std::string empty = write("empty.csv", "");
  EXPECT_NE(error_of(empty).find(":1: empty file"), std::string::npos);
  const std::string uneven = write("uneven.csv", "time_s,emg\n0,1\n0.001,2\n0.005,3\n0.006,4\n");
  EXPECT_NE(error_of(uneven).find("uneven sampling"), std::string::npos);
}

TEST(EmgRecording, InfiniteAndImpossibleCsvSamplesAreRefusedNamingTheLine) {
  // The 1e30 V sample calibrated the MVC to 2e28; inf made it infinite.
  const std::string huge = write("huge.csv", "time_s,emg\n0,1e-3\n0.001,1e30\n0.002,0\n");
  EXPECT_NE(error_of(huge).find(huge + ":3: sample 1e30 (column emg) is beyond any amplifier's "
                                       "range: accepted are |x| <= 2.14748e+09"),
            std::string::npos)
      << error_of(huge);
  const std::string inf = write("inf.csv", "time_s,emg\n0,1e-3\n0.001,0\n0.002,-inf\n");
  EXPECT_NE(error_of(inf).find(inf + ":4: sample -inf (column emg) is not finite"),
            std::string::npos)
      << error_of(inf);
  // Counts of a 24-bit converter are real samples, not impossible ones.
  const std::string counts = write("counts.csv", "time_s,emg\n0,8388607\n0.001,-8388608\n");
  EXPECT_EQ(error_of(counts), "");
  std::string wide = "time_s";
  for (int c = 0; c < 1025; ++c) wide += ",c" + std::to_string(c);
  const std::string many = write("many.csv", wide + "\n");
  EXPECT_NE(error_of(many).find(many + ":1: 1025 channels: accepted are at most 1024"),
            std::string::npos)
      << error_of(many);
}

TEST(EmgRecording, UnreadableEdfIsAnError) {
  const std::string real = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/biosppy_emg_1.edf";
  std::ifstream in(real, std::ios::binary);
  std::string head(300, '\0');
  in.read(head.data(), 300);
  const std::string trunc = temp("trunc.edf").string();
  std::ofstream(trunc, std::ios::binary) << head;
  EXPECT_NE(error_of(trunc).find(trunc + ": EDF header: 1 signals need a 512-byte header; the "
                                         "file has 300 bytes"),
            std::string::npos)
      << error_of(trunc);
  EXPECT_NE(error_of(temp("missing.edf").string()).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace myofem::io
