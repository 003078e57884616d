// EDF, BDF and GDF data records as the project reads them, checked against libbiosig (the
// library that read them before, linked here only): the same samples from real files, the same
// unit codes, and GDF's voltage units.
#include "io/biosig_records.hpp"

#include <biosig.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/emg_recording.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

const std::string kRealEdf = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/biosppy_emg_1.edf";
const std::string kGdf = std::string(MYOFEM_SOURCE_DIR) + "/tests/data/gdf/biosppy_emg_1_3s.gdf";

// Every channel's samples as libbiosig reads them (told the format: see biosig_records.hpp).
std::vector<std::vector<double>> libbiosig_samples(const std::string& path, enum FileFormat type) {
  HDRTYPE* hdr = constructHDR(0, 0);
  hdr->TYPE = type;
  hdr = sopen(path.c_str(), "r", hdr);
  EXPECT_FALSE(serror2(hdr)) << path;
  hdr->FLAG.ROW_BASED_CHANNELS = 0;
  const size_t records = biosig_get_number_of_records(hdr);
  EXPECT_EQ(sread(nullptr, 0, records, hdr), records);
  const size_t rows = hdr->data.size[0], cols = hdr->data.size[1];
  std::vector<std::vector<double>> out;
  for (size_t c = 0; c < cols; ++c)
    out.emplace_back(hdr->data.block + c * rows, hdr->data.block + (c + 1) * rows);
  sclose(hdr);
  destructHDR(hdr);
  return out;
}

void expect_same_as_libbiosig(const std::string& path, enum FileFormat type) {
  const SignalBlock ours = read_biosig_signals(path, read_biosig_header(path));
  const std::vector<std::vector<double>> theirs = libbiosig_samples(path, type);
  ASSERT_EQ(ours.samples.size(), theirs.size()) << path;
  for (size_t c = 0; c < theirs.size(); ++c) {
    ASSERT_EQ(ours.samples[c].size(), theirs[c].size()) << path;
    for (size_t i = 0; i < theirs[c].size(); ++i)
      ASSERT_DOUBLE_EQ(ours.samples[c][i], theirs[c][i]) << path << " channel " << c << " " << i;
  }
}

TEST(BiosigRecords, RealEdfAndGdfGiveLibbiosigsSamples) {
  expect_same_as_libbiosig(kRealEdf, EDF);
  expect_same_as_libbiosig(kGdf, GDF);
}

TEST(BiosigRecords, GdfUnitCodesMeanWhatLibbiosigSaysTheyMean) {
  EXPECT_EQ(PhysDimCode("V"), 4256);
  EXPECT_DOUBLE_EQ(volts_per_gdf_unit_code(PhysDimCode("uV")), 1e-6);
  EXPECT_DOUBLE_EQ(volts_per_gdf_unit_code(PhysDimCode("mV")), 1e-3);
  for (std::uint16_t prefix = 0; prefix < 32; ++prefix) {
    const std::uint16_t code = 4256 + prefix;
    const double theirs = PhysDimScale(code);
    if (std::isnan(theirs) || theirs == 0)
      EXPECT_EQ(volts_per_gdf_unit_code(code), 0.0) << prefix;
    else
      EXPECT_DOUBLE_EQ(volts_per_gdf_unit_code(code), theirs) << prefix;
  }
  EXPECT_EQ(volts_per_gdf_unit_code(PhysDimCode("mmHg")), 0.0);  // not a voltage
  EXPECT_EQ(volts_per_gdf_unit_code(0), 0.0);                    // unknown ("?")
}

TEST(BiosigRecords, AGdfInMicrovoltsIsReadInVolts) {
  // The fixture's signal is raw ADC counts (unit code 0); the same bytes labelled uV.
  std::ifstream in(kGdf, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  std::string bytes = s.str();
  constexpr size_t kSignalHeader = 256, kDimCodeBlock = 102;  // one signal: block offset = byte
  const std::uint16_t microvolt = PhysDimCode("uV");
  std::memcpy(bytes.data() + kSignalHeader + kDimCodeBlock, &microvolt, sizeof microvolt);
  const fs::path p = test::test_temp_dir("myofem_biosig_records") / "uv.gdf";
  std::ofstream(p, std::ios::binary) << bytes;
  const EmgRecording counts = read_emg(kGdf), volts = read_emg(p.string());
  ASSERT_EQ(volts.sample_count(), counts.sample_count());
  for (size_t i = 0; i < counts.sample_count(); ++i)
    ASSERT_DOUBLE_EQ(volts.data[0][i], counts.data[0][i] * 1e-6) << i;
}

}  // namespace
}  // namespace myofem::io
