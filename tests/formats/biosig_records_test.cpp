// EDF, BDF and GDF data records as the project reads them, checked against libbiosig (the
// library that read them before, linked here only): the same samples from real files, the same
// unit codes, and GDF's voltage units.
#include "formats/biosig_records.hpp"

#include <biosig.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/emg_recording.hpp"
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

// save2gdf (Debian's biosig-tools) converts `edf` to `format` (GDF, BDF, EDF) at `out`.
::testing::AssertionResult save2gdf(const fs::path& edf, const char* format, const fs::path& out) {
  if (std::system("command -v save2gdf > /dev/null 2>&1") != 0)
    return ::testing::AssertionFailure() << "save2gdf not installed (Debian's biosig-tools)";
  const std::string cmd = std::string("save2gdf -f=") + format + " " + edf.string() + " " +
                          out.string() + " > " + out.string() + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0) return ::testing::AssertionFailure() << cmd;
  return ::testing::AssertionSuccess();
}

// `theirs` holds `source`'s samples at its rate, each within `steps` of the source channel's
// 16-bit steps (its peak / 32767): save2gdf digitises again, on a scale of its own.
void expect_within_steps(const EmgRecording& theirs, const EmgRecording& source, double steps) {
  EXPECT_DOUBLE_EQ(theirs.sample_rate_hz, source.sample_rate_hz) << theirs.source;
  ASSERT_EQ(theirs.channels.size(), source.channels.size()) << theirs.source;
  ASSERT_EQ(theirs.sample_count(), source.sample_count()) << theirs.source;
  for (size_t c = 0; c < source.channels.size(); ++c) {
    double peak = 0;
    for (double x : source.data[c]) peak = std::max(peak, std::abs(x));
    for (size_t i = 0; i < source.sample_count(); ++i)
      ASSERT_NEAR(theirs.data[c][i], source.data[c][i], steps * 1.01 * peak / 32767)
          << theirs.source << " channel " << c << " sample " << i;
  }
}

// The reference tool's own output, not a file of ours: BioSig's save2gdf turns a valid 2000 Hz
// EDF of 0.5 ms records (one sample each) into GDF 2.51, whose record duration is a float64
// of 0.0005 s. Read as the rational of GDF 2.20 and before it was 3.5e-9 s (a 0.3 GHz "rate").
TEST(BiosigRecords, AGdf251ThatSave2gdfWritesFromA2kHzEdfReadsAsThatEdf) {
  const fs::path dir = test::test_temp_dir("myofem_biosig_save2gdf");
  EmgRecording rec;
  rec.sample_rate_hz = 2000;
  rec.channels = {"EMG1", "EMG2"};
  rec.data.assign(2, {});
  for (int i = 0; i < 1000; ++i) {
    rec.data[0].push_back(1e-3 * std::sin(0.01 * i));
    rec.data[1].push_back(-5e-4 * std::cos(0.03 * i));
  }
  const fs::path edf = dir / "emg_2k.edf", gdf = dir / "emg_2k.gdf";
  write_emg_edf(edf.string(), rec, /*samples_per_record=*/1);
  ASSERT_TRUE(save2gdf(edf, "GDF", gdf));
  std::ifstream in(gdf, std::ios::binary);
  char magic[9] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic), "GDF 2.51") << "save2gdf writes another version now";
  const EmgRecording from_gdf = read_emg(gdf.string());
  EXPECT_DOUBLE_EQ(from_gdf.sample_rate_hz, 2000.0);
  expect_within_steps(from_gdf, read_emg(edf.string()), 1);
  expect_same_as_libbiosig(gdf.string(), GDF);
}

// The same EDF as save2gdf writes it in BDF (24-bit) and EDF again: each read as that EDF,
// within two of its 16-bit steps (one step of each scale), and exactly as libbiosig reads it.
TEST(BiosigRecords, TheBdfAndEdfThatSave2gdfWritesReadAsTheirSource) {
  const fs::path dir = test::test_temp_dir("myofem_biosig_save2gdf_formats");
  EmgRecording rec;
  rec.sample_rate_hz = 1000;
  rec.channels = {"EMG"};
  rec.data.assign(1, {});
  for (int i = 0; i < 3000; ++i)
    rec.data[0].push_back(2e-3 * std::sin(0.05 * i) * std::cos(0.001 * i));
  const fs::path edf = dir / "source.edf";
  write_emg_edf(edf.string(), rec);
  const EmgRecording source = read_emg(edf.string());
  for (const auto& [format, type] : {std::pair{"BDF", BDF}, std::pair{"EDF", EDF}}) {
    const fs::path out = dir / (std::string("out.") + (type == BDF ? "bdf" : "edf"));
    ASSERT_TRUE(save2gdf(edf, format, out));
    expect_within_steps(read_emg(out.string()), source, 2);
    expect_same_as_libbiosig(out.string(), type);
  }
}

}  // namespace
}  // namespace myofem::io
