// The EDF/BDF/GDF header check: each way a header can lie is refused with the file and the
// field named, before libbiosig reads past the header.
#include "formats/biosig_header.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/emg_recording.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

// Two channels 'a' and 'b', 100 Hz, 3 s: three 1 s records of 100 samples per channel.
EmgRecording two_channels() {
  EmgRecording rec;
  rec.sample_rate_hz = 100;
  rec.channels = {"a", "b"};
  rec.data.assign(2, std::vector<double>(300));
  for (int i = 0; i < 300; ++i) {
    rec.data[0][i] = 1e-3 * ((i % 7) - 3);  // V: +-3 mV
    rec.data[1][i] = 2e-3 * ((i % 5) - 2);
  }
  return rec;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The project's EDF of two_channels(): 768 header bytes, 3 records of 400 bytes.
std::string valid_edf() {
  const fs::path p = test::test_temp_dir("myofem_biosig") / "valid.edf";
  write_emg_edf(p.string(), two_channels());
  return bytes_of(p);
}

// `edf` with the ASCII field at `at` (`width` bytes) replaced by `text`, space-padded.
std::string patched(std::string edf, size_t at, size_t width, const std::string& text) {
  std::string field = text;
  field.resize(width, ' ');
  edf.replace(at, width, field);
  return edf;
}

// Field offsets of a 2-signal EDF (fixed header, then each field for both signals).
constexpr size_t kRecordsAt = 236, kDurationAt = 244, kSignalsAt = 252;
constexpr size_t kPhysMinAt = 256 + 2 * 104, kPhysMaxAt = 256 + 2 * 112;
constexpr size_t kDigMinAt = 256 + 2 * 120, kSamplesAt = 256 + 2 * 216;

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path p = test::test_temp_dir("myofem_biosig") / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string error_of(const fs::path& p) {
  try {
    read_emg(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(BiosigHeader, AValidEdfParsesToWhatWasWritten) {
  const std::string edf = valid_edf();
  const BiosigHeader h = parse_biosig_header(edf, edf.size(), "valid.edf");
  EXPECT_EQ(h.format, BiosigHeader::Format::kEdf);
  EXPECT_EQ(h.signals, 2);
  EXPECT_EQ(h.records, 3);
  EXPECT_EQ(h.header_bytes, 768u);
  EXPECT_EQ(h.record_bytes, 400u);
  EXPECT_EQ(h.labels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(h.samples_per_record, (std::vector<std::int64_t>{100, 100}));
}

TEST(BiosigHeader, MoreSignalsThanTheFileHoldsIsRefusedBeforeLibbiosigReadsIt) {
  // The SIGSEGV: a header claiming 500 signals in a 1968-byte file.
  const fs::path p = write("many.edf", patched(valid_edf(), kSignalsAt, 4, "500"));
  EXPECT_NE(
      error_of(p).find(p.string() + ": EDF header: 500 signals need a 128256-byte header; the file "
                                    "has 1968 bytes"),
      std::string::npos)
      << error_of(p);
  // Three signals with a matching header size: signal 3's fields are data bytes, not numbers.
  std::string three = patched(valid_edf(), kSignalsAt, 4, "3");
  three = patched(three, 184, 8, "1024");
  const fs::path q = write("three.edf", three);
  EXPECT_NE(error_of(q).find(q.string() + ": EDF header"), std::string::npos) << error_of(q);
  const fs::path z = write("zero.edf", patched(valid_edf(), kSignalsAt, 4, "0"));
  EXPECT_NE(error_of(z).find("number of signals 0: accepted are 1 to 1024"), std::string::npos)
      << error_of(z);
}

TEST(BiosigHeader, NumericFieldsMustBeNumbers) {
  const fs::path p = write("word.edf", patched(valid_edf(), kRecordsAt, 8, "many"));
  EXPECT_NE(
      error_of(p).find(p.string() + ": EDF header field 'number of data records' (bytes 236-243) = "
                                    "'many': not an integer"),
      std::string::npos)
      << error_of(p);
  const fs::path d = write("dur.edf", patched(valid_edf(), kDurationAt, 8, "0"));
  EXPECT_NE(error_of(d).find("'duration of a data record' (bytes 244-251) = '0': must be > 0 s"),
            std::string::npos)
      << error_of(d);
  const fs::path i = write("inf.edf", patched(valid_edf(), kPhysMaxAt, 8, "inf"));
  EXPECT_NE(error_of(i).find("'physical maximum' (bytes 480-487) = 'inf': not finite"),
            std::string::npos)
      << error_of(i);
  const fs::path h = write("hdr.edf", patched(valid_edf(), 184, 8, "512"));
  EXPECT_NE(error_of(h).find("must be 256 x (1 + number of signals) = 768"), std::string::npos)
      << error_of(h);
}

TEST(BiosigHeader, EmptyScalesAreRefusedNamingTheSignal) {
  // The "emg.mvc = inf": digital minimum equal to the maximum.
  const fs::path p = write("dig.edf", patched(valid_edf(), kDigMinAt, 8, "32767"));
  EXPECT_NE(error_of(p).find(p.string() +
                             ": EDF header: signal 1 'a': digital range 32767..32767: accepted "
                             "is min < max within -32768..32767"),
            std::string::npos)
      << error_of(p);
  std::string flat = patched(valid_edf(), kPhysMinAt + 8, 8, "5");
  flat = patched(flat, kPhysMaxAt + 8, 8, "5");
  const fs::path q = write("phys.edf", flat);
  EXPECT_NE(error_of(q).find("signal 2 'b': physical minimum equals maximum"), std::string::npos)
      << error_of(q);
}

TEST(BiosigHeader, RecordsTheFileDoesNotHoldAreRefused) {
  const std::string edf = valid_edf();
  const fs::path p = write("trunc.edf", edf.substr(0, edf.size() - 500));
  EXPECT_NE(error_of(p).find(p.string() +
                             ": EDF header: 3 data records of 400 bytes claimed, but the file "
                             "holds 700 bytes after its 768-byte header (1 records)"),
            std::string::npos)
      << error_of(p);
  const fs::path big = write("spr.edf", patched(edf, kSamplesAt, 8, "99999999"));
  EXPECT_NE(error_of(big).find("signal 1 'a': 99999999 samples per record of 2 bytes"),
            std::string::npos)
      << error_of(big);
  std::string mixed = patched(edf, kSamplesAt + 8, 8, "50");
  const fs::path m = write("mixed.edf", mixed);
  EXPECT_NE(error_of(m).find("signal 2 'b' has 50 samples per record, signal 1 has 100"),
            std::string::npos)
      << error_of(m);
}

TEST(BiosigHeader, UnknownRecordCountReadsTheWholeRecordsPresent) {
  const std::string edf = valid_edf();
  // -1 ("unknown", a recording still being written) and a half record at the end.
  const fs::path p = write("open.edf", patched(edf, kRecordsAt, 8, "-1").substr(0, 768 + 1000));
  const BiosigHeader h = read_biosig_header(p.string());
  EXPECT_EQ(h.records, 2);
  const fs::path z = write("none.edf", patched(edf, kRecordsAt, 8, "0"));
  EXPECT_NE(error_of(z).find("number of data records 0"), std::string::npos) << error_of(z);
}

TEST(BiosigHeader, OtherFilesAreRefusedByTheirFirstBytes) {
  const fs::path p = write("text.edf", std::string(300, 'x'));
  EXPECT_NE(error_of(p).find(p.string() + ": not an EDF, BDF or GDF file"), std::string::npos)
      << error_of(p);
  const fs::path s = write("short.edf", "0       ");
  EXPECT_NE(error_of(s).find(s.string() + ": 8 bytes: too short for an EDF, BDF or GDF header"),
            std::string::npos)
      << error_of(s);
  const fs::path d = test::test_temp_dir("myofem_biosig") / "dir.edf";
  fs::create_directories(d);
  EXPECT_NE(error_of(d).find(d.string() + ": not a regular file"), std::string::npos)
      << error_of(d);
}

// A BDF (BioSemi's 24-bit EDF) of the same samples as valid_edf(), digital = round(V / 1 uV).
std::string bdf_of(const EmgRecording& rec) {
  std::string edf = valid_edf();
  std::string head = edf.substr(0, 768);
  head.replace(0, 8,
               std::string("\xff"
                           "BIOSEMI",
                           8));
  head = patched(head, 192, 44, "24BIT");
  for (size_t c = 0; c < 2; ++c) {
    head = patched(head, kPhysMinAt + 8 * c, 8, "-8388608");
    head = patched(head, kPhysMaxAt + 8 * c, 8, "8388607");
    head = patched(head, kDigMinAt + 8 * c, 8, "-8388608");
    head = patched(head, kDigMinAt + 16 + 8 * c, 8, "8388607");
  }
  std::string data;
  for (int r = 0; r < 3; ++r)
    for (size_t c = 0; c < 2; ++c)
      for (int i = r * 100; i < (r + 1) * 100; ++i) {
        const auto d = static_cast<std::int32_t>(std::lround(rec.data[c][i] * 1e6));
        const auto u = static_cast<std::uint32_t>(d);
        data += static_cast<char>(u & 0xff);
        data += static_cast<char>((u >> 8) & 0xff);
        data += static_cast<char>((u >> 16) & 0xff);
      }
  return head + data;
}

TEST(BiosigHeader, ABdfIsCheckedAndReadWith24BitSamples) {
  const EmgRecording rec = two_channels();
  const fs::path p = write("rec.bdf", bdf_of(rec));
  const BiosigHeader h = read_biosig_header(p.string());
  EXPECT_EQ(h.format, BiosigHeader::Format::kBdf);
  EXPECT_EQ(h.record_bytes, 600u);
  const EmgRecording back = read_emg(p.string());
  ASSERT_EQ(back.sample_count(), 300u);
  for (int i = 0; i < 300; ++i) {
    ASSERT_NEAR(back.data[0][i], rec.data[0][i], 1e-9) << i;
    ASSERT_NEAR(back.data[1][i], rec.data[1][i], 1e-9) << i;
  }
  // 16-bit digital limits do not bind a BDF; 24-bit ones do.
  std::string wide = bdf_of(rec);
  wide = patched(wide, kDigMinAt, 8, "-9000000");
  const fs::path w = write("wide.bdf", wide);
  EXPECT_NE(error_of(w).find("accepted is min < max within -8388608..8388607"), std::string::npos)
      << error_of(w);
}

TEST(BiosigHeader, AnEdfIsReadAsAnEdfWhateverItsDataLookLike) {
  // Found by fuzzing: another format's magic in the data made libbiosig read the file as that
  // format and crash. The project reads EDF and BDF records itself.
  const EmgRecording rec = two_channels();
  std::string edf = valid_edf();
  const std::string magic = "ALPHA-TRACE-MEDICAL";
  edf.replace(768 + 200, magic.size(), magic);  // in channel 'b' of record 1
  // And one sample below the digital minimum (-32767): saturated, read as NaN and counted.
  edf[768] = '\x00';
  edf[769] = '\x80';  // -32768
  const fs::path p = write("magic.edf", edf);
  const EmgRecording back = read_emg(p.string());
  ASSERT_EQ(back.sample_count(), 300u);
  EXPECT_EQ(back.nan_samples, 1);
  EXPECT_EQ(back.data[0][0], 0.0);
  for (int i = 1; i < 100; ++i) ASSERT_NEAR(back.data[0][i], rec.data[0][i], 1e-7) << i;
  for (int i = 10; i < 300; ++i) ASSERT_NEAR(back.data[1][i], rec.data[1][i], 1e-7) << i;
}

TEST(BiosigHeader, ImpossibleSamplesAreRefusedWithRecordAndChannel) {
  // Channel b's physical range 1e30 uV: its samples come out beyond any amplifier's range.
  std::string edf = patched(valid_edf(), kPhysMinAt + 8, 8, "-1e30");
  edf = patched(edf, kPhysMaxAt + 8, 8, "1e30");
  const fs::path p = write("huge.edf", edf);
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p.string() + ": record 1, channel 2 'b', sample 1: "), std::string::npos) << e;
  EXPECT_NE(e.find(" V is beyond any amplifier's range (accepted: |x| <= 10 V"), std::string::npos)
      << e;
}

TEST(BiosigHeader, AGdfWrittenByLibbiosigIsCheckedAndReadAsTheEdf) {
  const std::string real = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/biosppy_emg_1.edf";
  const std::string gdf = std::string(MYOFEM_SOURCE_DIR) + "/tests/data/gdf/biosppy_emg_1_3s.gdf";
  const BiosigHeader h = read_biosig_header(gdf);
  EXPECT_EQ(h.format, BiosigHeader::Format::kGdf2);
  EXPECT_EQ(h.signals, 1);
  EXPECT_EQ(h.records, 3);
  EXPECT_EQ(h.header_bytes, 768u);  // 256 fixed, 256 for the signal, 256 of tagged fields
  EXPECT_EQ(h.samples_per_record, std::vector<std::int64_t>{1000});
  const EmgRecording a = read_emg(gdf), b = read_emg(real);
  ASSERT_EQ(a.sample_count(), 3000u);
  for (size_t i = 0; i < a.sample_count(); ++i) ASSERT_EQ(a.data[0][i], b.data[0][i]) << i;
  // The header claiming 40 signals, then 9 records: refused before libbiosig reads them.
  std::string bytes;
  {
    std::ifstream in(gdf, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  std::string many = bytes;
  const std::uint16_t forty = 40;
  std::memcpy(many.data() + 252, &forty, sizeof forty);
  const fs::path m = write("many.gdf", many);
  EXPECT_NE(error_of(m).find(m.string() + ": GDF header: 40 signals need a 10496-byte header"),
            std::string::npos)
      << error_of(m);
  std::string nine = bytes;
  const std::int64_t records = 9;
  std::memcpy(nine.data() + 236, &records, sizeof records);
  const fs::path n = write("nine.gdf", nine);
  EXPECT_NE(error_of(n).find("9 data records of 2000 bytes claimed, but the file holds 6000"),
            std::string::npos)
      << error_of(n);
  // A tagged field claiming more bytes than the header has (found by fuzzing: libbiosig
  // walked past its buffer and crashed).
  std::string tag = bytes;
  const char long_tag[4] = {7, '\xe8', '\x07', '\x01'};  // tag 7, 67560 bytes
  std::memcpy(tag.data() + 512, long_tag, sizeof long_tag);
  const fs::path g = write("tag.gdf", tag);
  EXPECT_NE(error_of(g).find("tagged field 7 at byte 512 claims 67560 bytes, past the header's "
                             "end at byte 768"),
            std::string::npos)
      << error_of(g);
  std::string type = bytes;
  const std::uint32_t unknown = 99;
  std::memcpy(type.data() + 256 + 220, &unknown, sizeof unknown);
  const fs::path t = write("type.gdf", type);
  EXPECT_NE(error_of(t).find("signal 1 'EMG': sample type 99"), std::string::npos) << error_of(t);
}

}  // namespace
}  // namespace myofem::io
