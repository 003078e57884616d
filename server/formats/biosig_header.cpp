#include "formats/biosig_header.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "formats/file_limits.hpp"

namespace myofem::io {
namespace {

constexpr std::uintmax_t kFixedHeaderBytes = 256;
constexpr std::uintmax_t kSignalHeaderBytes = 256;  // per signal, in every format here

// Byte offsets of the fixed-header fields read here (all formats share them).
constexpr size_t kHeaderBytesAt = 184;
constexpr size_t kRecordsAt = 236;
constexpr size_t kDurationAt = 244;
// GDF versions from which the record duration is a float64, not a rational (libbiosig).
constexpr double kGdfFloatDurationSince = 2.21;
constexpr size_t kSignalsAt = 252;

// Per-signal fields, stored field by field for all signals: the offset of each field's block
// after the fixed header, in bytes per signal (EDF/BDF ASCII widths; GDF's binary layout has
// its blocks at the same multiples).
constexpr size_t kLabelBlock = 0;          // 16 bytes each
constexpr size_t kPhysDimBlock = 96;       // 8 (EDF/BDF: after the 80-byte transducer)
constexpr size_t kGdf2DimCodeBlock = 102;  // uint16 (GDF 2: after a 6-byte dimension text)
constexpr size_t kPhysMinBlock = 104;      // 8
constexpr size_t kPhysMaxBlock = 112;      // 8
constexpr size_t kDigMinBlock = 120;       // 8
constexpr size_t kDigMaxBlock = 128;       // 8
constexpr size_t kEdfSamplesBlock = 216;   // 8 ASCII
constexpr size_t kGdfSamplesBlock = 216;   // uint32
constexpr size_t kGdfTypeBlock = 220;      // uint32

const char* format_name(BiosigHeader::Format f) {
  switch (f) {
    case BiosigHeader::Format::kEdf:
      return "EDF";
    case BiosigHeader::Format::kBdf:
      return "BDF";
    case BiosigHeader::Format::kGdf1:
    case BiosigHeader::Format::kGdf2:
      return "GDF";
  }
  return "?";
}

// Reads one header; `head` is known to hold every byte a field names (checked before use).
class HeaderFields {
 public:
  HeaderFields(std::string_view head, std::string path, BiosigHeader::Format f)
      : head_(head), path_(std::move(path)), format_(f) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": " + format_name(format_) + " header: " + what);
  }
  [[noreturn]] void fail_field(const char* name, size_t at, size_t width,
                               const std::string& what) const {
    throw std::runtime_error(path_ + ": " + format_name(format_) + " header field '" + name +
                             "' (bytes " + std::to_string(at) + "-" +
                             std::to_string(at + width - 1) + ") = '" + text(at, width) +
                             "': " + what);
  }

  // An ASCII field with its padding (spaces, NULs) trimmed.
  std::string text(size_t at, size_t width) const {
    std::string s(head_.substr(at, width));
    const auto last = s.find_last_not_of(std::string(" \0", 2));
    s.resize(last == std::string::npos ? 0 : last + 1);
    const auto first = s.find_first_not_of(' ');
    return first == std::string::npos ? "" : s.substr(first);
  }
  std::int64_t ascii_integer(const char* name, size_t at, size_t width) const {
    const std::string s = text(at, width);
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') fail_field(name, at, width, "not an integer");
    return v;
  }
  double ascii_number(const char* name, size_t at, size_t width) const {
    const std::string s = text(at, width);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') fail_field(name, at, width, "not a number");
    if (!std::isfinite(v)) fail_field(name, at, width, "not finite");
    return v;
  }
  template <typename T>
  T binary(size_t at) const {  // little-endian, as GDF stores it (and this machine)
    T v;
    std::memcpy(&v, head_.data() + at, sizeof v);
    return v;
  }

 private:
  std::string_view head_;
  std::string path_;
  BiosigHeader::Format format_;
};

BiosigHeader::Format identify(std::string_view head, const std::string& path) {
  if (head.size() < kFixedHeaderBytes) {
    throw std::runtime_error(path + ": " + std::to_string(head.size()) +
                             " bytes: too short for an EDF, BDF or GDF header (256 bytes)");
  }
  if (head.substr(0, 8) == std::string_view("0       ", 8)) return BiosigHeader::Format::kEdf;
  if (head.substr(0, 8) == std::string_view("\xff"
                                            "BIOSEMI",
                                            8))
    return BiosigHeader::Format::kBdf;
  if (head.substr(0, 6) == "GDF 1.") return BiosigHeader::Format::kGdf1;
  if (head.substr(0, 6) == "GDF 2.") return BiosigHeader::Format::kGdf2;
  throw std::runtime_error(path +
                           ": not an EDF, BDF or GDF file (EDF starts with '0' and 7 spaces, "
                           "BDF with 0xFF 'BIOSEMI', GDF with 'GDF 1.' or 'GDF 2.')");
}

int signal_count(const HeaderFields& h, BiosigHeader::Format f) {
  std::int64_t ns = 0;
  if (f == BiosigHeader::Format::kGdf2) {
    ns = h.binary<std::uint16_t>(kSignalsAt);
  } else if (f == BiosigHeader::Format::kGdf1) {
    ns = h.binary<std::uint32_t>(kSignalsAt);
  } else {
    ns = h.ascii_integer("number of signals", kSignalsAt, 4);
  }
  if (ns < 1 || ns > kMaxRecordingChannels) {
    h.fail("number of signals " + std::to_string(ns) + ": accepted are 1 to " +
           std::to_string(kMaxRecordingChannels));
  }
  return static_cast<int>(ns);
}

// At least one sample per record, and no more than the whole file could hold.
void check_samples_per_record(const HeaderFields& h, const std::string& sig, std::int64_t spr,
                              int sample_bytes, std::uintmax_t file_bytes) {
  if (spr >= 1 && static_cast<std::uintmax_t>(spr) <= file_bytes / sample_bytes) return;
  h.fail(sig + ": " + std::to_string(spr) + " samples per record of " +
         std::to_string(sample_bytes) + " bytes: accepted are 1 up to what the file's " +
         std::to_string(file_bytes) + " bytes hold");
}

// EDF and BDF: the ASCII per-signal fields.
void read_ascii_signals(const HeaderFields& h, BiosigHeader* out, std::uintmax_t file_bytes) {
  const bool bdf = out->format == BiosigHeader::Format::kBdf;
  const std::int64_t digital_low = bdf ? -(1 << 23) : -(1 << 15);
  const std::int64_t digital_high = bdf ? (1 << 23) - 1 : (1 << 15) - 1;
  const std::uint32_t sample_type = bdf ? kGdfInt24 : kGdfInt16;
  const int sample_bytes = biosig_sample_bytes(sample_type);
  const size_t ns = static_cast<size_t>(out->signals);
  for (size_t i = 0; i < ns; ++i) {
    const auto at = [&](size_t block, size_t width) {
      return kFixedHeaderBytes + block * ns + width * i;
    };
    out->labels.push_back(h.text(at(kLabelBlock, 16), 16));
    const double phys_min = h.ascii_number("physical minimum", at(kPhysMinBlock, 8), 8);
    const double phys_max = h.ascii_number("physical maximum", at(kPhysMaxBlock, 8), 8);
    const std::int64_t dig_min = h.ascii_integer("digital minimum", at(kDigMinBlock, 8), 8);
    const std::int64_t dig_max = h.ascii_integer("digital maximum", at(kDigMaxBlock, 8), 8);
    const std::string sig = "signal " + std::to_string(i + 1) + " '" + out->labels.back() + "'";
    if (phys_min == phys_max)
      h.fail(sig + ": physical minimum equals maximum (" + std::to_string(phys_min) +
             "): no scale");
    if (dig_min < digital_low || dig_max > digital_high || !(dig_min < dig_max))
      h.fail(sig + ": digital range " + std::to_string(dig_min) + ".." + std::to_string(dig_max) +
             ": accepted is min < max within " + std::to_string(digital_low) + ".." +
             std::to_string(digital_high));
    const std::int64_t spr =
        h.ascii_integer("number of samples in each data record", at(kEdfSamplesBlock, 8), 8);
    check_samples_per_record(h, sig, spr, sample_bytes, file_bytes);
    const std::string unit = h.text(at(kPhysDimBlock, 8), 8);
    out->scales.push_back({phys_min, phys_max, static_cast<double>(dig_min),
                           static_cast<double>(dig_max), unit, volts_per_unit(unit), sample_type});
    out->samples_per_record.push_back(spr);
    out->record_bytes += static_cast<std::uintmax_t>(spr) * sample_bytes;
  }
}

// GDF 1 and 2: the binary per-signal fields.
void read_binary_signals(const HeaderFields& h, BiosigHeader* out, std::uintmax_t file_bytes) {
  const bool gdf2 = out->format == BiosigHeader::Format::kGdf2;
  const size_t ns = static_cast<size_t>(out->signals);
  for (size_t i = 0; i < ns; ++i) {
    const auto at = [&](size_t block, size_t width) {
      return kFixedHeaderBytes + block * ns + width * i;
    };
    out->labels.push_back(h.text(at(kLabelBlock, 16), 16));
    const std::string sig = "signal " + std::to_string(i + 1) + " '" + out->labels.back() + "'";
    const double phys_min = h.binary<double>(at(kPhysMinBlock, 8));
    const double phys_max = h.binary<double>(at(kPhysMaxBlock, 8));
    const double dig_min = gdf2 ? h.binary<double>(at(kDigMinBlock, 8))
                                : static_cast<double>(h.binary<std::int64_t>(at(kDigMinBlock, 8)));
    const double dig_max = gdf2 ? h.binary<double>(at(kDigMaxBlock, 8))
                                : static_cast<double>(h.binary<std::int64_t>(at(kDigMaxBlock, 8)));
    if (!std::isfinite(phys_min) || !std::isfinite(phys_max) || phys_min == phys_max)
      h.fail(sig + ": physical range " + std::to_string(phys_min) + ".." +
             std::to_string(phys_max) + ": finite and not empty is accepted");
    if (!std::isfinite(dig_min) || !std::isfinite(dig_max) || !(dig_min < dig_max))
      h.fail(sig + ": digital range " + std::to_string(dig_min) + ".." + std::to_string(dig_max) +
             ": finite with min < max is accepted");
    const std::uint32_t type = h.binary<std::uint32_t>(at(kGdfTypeBlock, 4));
    const int sample_bytes = biosig_sample_bytes(type);
    if (sample_bytes == 0)
      h.fail(sig + ": sample type " + std::to_string(type) +
             ": accepted are 1-8 (integers), 16 and 17 (float32, float64), 279 (int24)");
    const std::int64_t spr = h.binary<std::uint32_t>(at(kGdfSamplesBlock, 4));
    check_samples_per_record(h, sig, spr, sample_bytes, file_bytes);
    // GDF 2 names the unit by code (its 6-byte text is obsolete); GDF 1 by text, as EDF.
    const std::string unit = gdf2 ? "" : h.text(at(kPhysDimBlock, 8), 8);
    const double volts =
        gdf2 ? volts_per_gdf_unit_code(h.binary<std::uint16_t>(at(kGdf2DimCodeBlock, 2)))
             : volts_per_unit(unit);
    out->scales.push_back({phys_min, phys_max, dig_min, dig_max, unit, volts, type});
    out->samples_per_record.push_back(spr);
    out->record_bytes += static_cast<std::uintmax_t>(spr) * sample_bytes;
  }
}

// GDF 2's tagged fields (header 3), between the signal headers at `from` and the header's
// end: each a tag byte and a 24-bit little-endian length, then that many bytes; tag 0 ends
// the list. libbiosig walks them as they say (a length past the header crashed it).
void check_gdf_tags(const HeaderFields& h, std::string_view head, std::uintmax_t from,
                    std::uintmax_t header_bytes) {
  constexpr std::uintmax_t kTagHeadBytes = 4;
  if (head.size() < header_bytes)
    h.fail("header length " + std::to_string(header_bytes) + " bytes, but only " +
           std::to_string(head.size()) + " were read");
  std::uintmax_t at = from;
  while (at + kTagHeadBytes <= header_bytes) {
    const auto tag = static_cast<unsigned char>(head[at]);
    if (tag == 0) return;
    const std::uintmax_t length =
        static_cast<unsigned char>(head[at + 1]) |
        static_cast<unsigned>(static_cast<unsigned char>(head[at + 2])) << 8 |
        static_cast<unsigned>(static_cast<unsigned char>(head[at + 3])) << 16;
    if (at + kTagHeadBytes + length > header_bytes)
      h.fail("tagged field " + std::to_string(tag) + " at byte " + std::to_string(at) + " claims " +
             std::to_string(length) + " bytes, past the header's end at byte " +
             std::to_string(header_bytes));
    at += kTagHeadBytes + length;
  }
}

}  // namespace

int biosig_sample_bytes(std::uint32_t sample_type) {
  switch (sample_type) {
    case kGdfInt8:
    case kGdfUint8:
      return 1;
    case kGdfInt16:
    case kGdfUint16:
      return 2;
    case kGdfInt24:
      return 3;
    case kGdfInt32:
    case kGdfUint32:
    case kGdfFloat32:
      return 4;
    case kGdfInt64:
    case kGdfUint64:
    case kGdfFloat64:
      return 8;
    default:
      return 0;
  }
}

double volts_per_unit(const std::string& unit) {
  if (unit == "V") return 1.0;
  if (unit == "mV") return 1e-3;
  if (unit == "uV" || unit == "\xc2\xb5V" || unit == "\xb5V") return 1e-6;
  if (unit == "nV") return 1e-9;
  if (unit == "kV") return 1e3;
  return 0.0;
}

double volts_per_gdf_unit_code(std::uint16_t code) {
  constexpr std::uint16_t kVolt = 4256;        // ISO/IEEE 11073-10101's V
  constexpr std::uint16_t kPrefixBits = 0x1F;  // the code's low 5 bits: the decimal prefix
  // By prefix code: none, deca, hecto, kilo, mega, giga, tera, peta, exa, zetta, yotta, 5
  // unassigned, deci, centi, milli, micro, nano, pico, femto, atto, zepto, yocto, 6 unassigned.
  static constexpr double kPrefix[32] = {
      1,    1e1,  1e2,  1e3,  1e6,  1e9,   1e12,  1e15,  1e18,  1e21,  1e24, 0, 0, 0, 0, 0,
      1e-1, 1e-2, 1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 1e-18, 1e-21, 1e-24, 0,    0, 0, 0, 0, 0};
  if ((code & ~kPrefixBits) != kVolt) return 0.0;
  return kPrefix[code & kPrefixBits];
}

std::uintmax_t biosig_header_span(std::string_view first_256_bytes) {
  if (first_256_bytes.size() < kFixedHeaderBytes) return kFixedHeaderBytes;
  std::int64_t ns = 0;
  const std::string_view head = first_256_bytes;
  if (head.substr(0, 6) == "GDF 2.") {
    std::uint16_t v, blocks;
    std::memcpy(&v, head.data() + kSignalsAt, sizeof v);
    std::memcpy(&blocks, head.data() + kHeaderBytesAt, sizeof blocks);
    ns = v;
    // GDF 2's tagged fields follow the signal headers, inside the declared header length.
    if (ns >= 1 && ns <= kMaxRecordingChannels)
      return std::max<std::uintmax_t>(kFixedHeaderBytes * (1 + static_cast<std::uintmax_t>(ns)),
                                      std::uintmax_t{blocks} * 256);
  } else if (head.substr(0, 6) == "GDF 1.") {
    std::uint32_t v;
    std::memcpy(&v, head.data() + kSignalsAt, sizeof v);
    ns = v;
  } else {
    ns = std::atoi(std::string(head.substr(kSignalsAt, 4)).c_str());
  }
  if (ns < 1 || ns > kMaxRecordingChannels) return kFixedHeaderBytes;
  return kFixedHeaderBytes + kSignalHeaderBytes * static_cast<std::uintmax_t>(ns);
}

BiosigHeader parse_biosig_header(std::string_view head, std::uintmax_t file_bytes,
                                 const std::string& path) {
  BiosigHeader out;
  out.format = identify(head, path);
  const HeaderFields h(head, path, out.format);
  out.signals = signal_count(h, out.format);
  const std::uintmax_t needed =
      kFixedHeaderBytes + kSignalHeaderBytes * static_cast<std::uintmax_t>(out.signals);
  if (head.size() < needed || file_bytes < needed) {
    h.fail(std::to_string(out.signals) + " signals need a " + std::to_string(needed) +
           "-byte header; the file has " + std::to_string(file_bytes) + " bytes");
  }

  std::int64_t declared_header = 0;
  std::int64_t records = 0;
  if (out.is_gdf()) {
    declared_header = out.format == BiosigHeader::Format::kGdf2
                          ? std::int64_t{h.binary<std::uint16_t>(kHeaderBytesAt)} * 256
                          : h.binary<std::int64_t>(kHeaderBytesAt);
    records = h.binary<std::int64_t>(kRecordsAt);
    // The record duration: a rational (two uint32) up to GDF 2.20, a float64 from 2.21 on, as
    // libbiosig writes it (a 0.0005 s float64 read as a rational is 3.5e-9 s: both its halves
    // are nonzero, so the version, not the bytes, must say which).
    const double version = std::strtod(std::string(head.substr(4, 4)).c_str(), nullptr);
    if (out.format == BiosigHeader::Format::kGdf2 && version >= kGdfFloatDurationSince) {
      const double seconds = h.binary<double>(kDurationAt);
      if (!(std::isfinite(seconds) && seconds > 0))
        h.fail("duration of a data record (bytes 244-251, a float64 in GDF " +
               std::string(head.substr(4, 4)) + "): " + std::to_string(seconds) +
               " s, must be a positive number of seconds");
      out.record_seconds = seconds;
    } else {
      const auto num = h.binary<std::uint32_t>(kDurationAt);
      const auto den = h.binary<std::uint32_t>(kDurationAt + 4);
      if (num == 0 || den == 0)
        h.fail("duration of a data record (bytes 244-251, two uint32 in GDF " +
               std::string(head.substr(4, 4)) + "): " + std::to_string(num) + " / " +
               std::to_string(den) + ", must be a positive rational");
      out.record_seconds = static_cast<double>(num) / den;
    }
    // GDF 2 may append tagged fields after the signal headers.
    if (declared_header < static_cast<std::int64_t>(needed) ||
        static_cast<std::uintmax_t>(declared_header) > file_bytes)
      h.fail("header length " + std::to_string(declared_header) + " bytes: accepted is " +
             std::to_string(needed) + " (256 per signal and the fixed 256) up to the file's " +
             std::to_string(file_bytes));
    read_binary_signals(h, &out, file_bytes);
    if (out.format == BiosigHeader::Format::kGdf2)
      check_gdf_tags(h, head, needed, static_cast<std::uintmax_t>(declared_header));
  } else {
    declared_header = h.ascii_integer("number of bytes in header record", kHeaderBytesAt, 8);
    if (declared_header != static_cast<std::int64_t>(needed))
      h.fail_field("number of bytes in header record", kHeaderBytesAt, 8,
                   "must be 256 x (1 + number of signals) = " + std::to_string(needed));
    records = h.ascii_integer("number of data records", kRecordsAt, 8);
    const double duration = h.ascii_number("duration of a data record", kDurationAt, 8);
    if (!(duration > 0)) h.fail_field("duration of a data record", kDurationAt, 8, "must be > 0 s");
    out.record_seconds = duration;
    read_ascii_signals(h, &out, file_bytes);
  }
  out.header_bytes = static_cast<std::uintmax_t>(declared_header);

  for (int i = 1; i < out.signals; ++i) {
    if (out.samples_per_record[i] != out.samples_per_record[0])
      h.fail("signal " + std::to_string(i + 1) + " '" + out.labels[i] + "' has " +
             std::to_string(out.samples_per_record[i]) + " samples per record, signal 1 has " +
             std::to_string(out.samples_per_record[0]) +
             ": channels of different sample rates are not supported");
  }
  const std::uintmax_t data_bytes = file_bytes - out.header_bytes;
  const std::uintmax_t whole_records = data_bytes / out.record_bytes;
  if (records == -1) {
    records = static_cast<std::int64_t>(whole_records);  // "unknown": what is there
  } else if (records < 1) {
    h.fail("number of data records " + std::to_string(records) +
           ": accepted are -1 (unknown) and 1 or more");
  } else if (static_cast<std::uintmax_t>(records) > whole_records) {
    h.fail(std::to_string(records) + " data records of " + std::to_string(out.record_bytes) +
           " bytes claimed, but the file holds " + std::to_string(data_bytes) +
           " bytes after its " + std::to_string(out.header_bytes) + "-byte header (" +
           std::to_string(whole_records) + " records): truncated or not this format");
  }
  if (records < 1) h.fail("no whole data record after the header");
  out.records = records;
  const std::uintmax_t samples = static_cast<std::uintmax_t>(records) *
                                 static_cast<std::uintmax_t>(out.signals) *
                                 static_cast<std::uintmax_t>(out.samples_per_record[0]);
  if (samples > static_cast<std::uintmax_t>(kMaxRecordingSamples))
    h.fail(std::to_string(samples) + " samples: more than a recording may hold (" +
           std::to_string(kMaxRecordingSamples) + "); split it");
  return out;
}

BiosigHeader read_biosig_header(const std::string& path) {
  const std::uintmax_t bytes = checked_file_size(path, kMaxRecordingFileBytes, "EMG recording");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::string head(static_cast<size_t>(std::min<std::uintmax_t>(bytes, kFixedHeaderBytes)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const std::uintmax_t span = std::min(bytes, biosig_header_span(head));
  if (span > head.size()) {
    const size_t had = head.size();
    head.resize(static_cast<size_t>(span));
    in.read(head.data() + had, static_cast<std::streamsize>(span - had));
  }
  if (!in) throw std::runtime_error(path + ": read failed");
  return parse_biosig_header(head, bytes, path);
}

}  // namespace myofem::io
