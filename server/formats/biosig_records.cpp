#include "formats/biosig_records.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace myofem::io {
namespace {

template <typename T>
double stored(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // little-endian, as the formats store it (and this machine)
  return static_cast<double>(v);
}

// A 24-bit little-endian two's-complement sample (BDF, GDF int24).
double stored_int24(const unsigned char* p) {
  std::uint32_t u = 0;
  for (int b = 0; b < 3; ++b) u |= static_cast<std::uint32_t>(p[b]) << (8 * b);
  constexpr std::uint32_t kSign = std::uint32_t{1} << 23;
  return static_cast<double>(static_cast<std::int32_t>(u ^ kSign) -
                             static_cast<std::int32_t>(kSign));
}

// One stored sample of a type the header check accepted (biosig_sample_bytes > 0).
double stored_sample(const unsigned char* p, std::uint32_t type) {
  switch (type) {
    case kGdfInt8:
      return stored<std::int8_t>(p);
    case kGdfUint8:
      return stored<std::uint8_t>(p);
    case kGdfInt16:
      return stored<std::int16_t>(p);
    case kGdfUint16:
      return stored<std::uint16_t>(p);
    case kGdfInt24:
      return stored_int24(p);
    case kGdfInt32:
      return stored<std::int32_t>(p);
    case kGdfUint32:
      return stored<std::uint32_t>(p);
    case kGdfInt64:
      return stored<std::int64_t>(p);
    case kGdfUint64:
      return stored<std::uint64_t>(p);
    case kGdfFloat32:
      return stored<float>(p);
    case kGdfFloat64:
      return stored<double>(p);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

SignalBlock read_biosig_signals(const std::string& path, const BiosigHeader& h) {
  const size_t ns = static_cast<size_t>(h.signals);
  const size_t per_record = static_cast<size_t>(h.samples_per_record[0]);
  SignalBlock out;
  out.sample_rate_hz = static_cast<double>(per_record) / h.record_seconds;
  out.labels = h.labels;
  out.samples.assign(ns, std::vector<double>(per_record * static_cast<size_t>(h.records)));
  for (const auto& s : h.scales) out.volts_per_unit.push_back(s.volts_per_unit);

  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.header_bytes));
  std::vector<unsigned char> record(h.record_bytes);
  for (std::int64_t r = 0; r < h.records; ++r) {
    if (!in.read(reinterpret_cast<char*>(record.data()),
                 static_cast<std::streamsize>(record.size())))
      throw std::runtime_error(path + ": data record " + std::to_string(r + 1) +
                               " could not be read (the file changed while it was read?)");
    const unsigned char* p = record.data();
    for (size_t c = 0; c < ns; ++c) {
      const BiosigHeader::Scale& s = h.scales[c];
      const int bytes = biosig_sample_bytes(s.sample_type);
      // physical = offset + gain * digital with offset = physical_min - gain * digital_min,
      // libbiosig's form (its Cal and Off), each operation rounded on its own (no fused
      // multiply-add: see CMakeLists.txt), so that a sample is the same double through either.
      const double gain = (s.physical_max - s.physical_min) / (s.digital_max - s.digital_min);
      const double offset = s.physical_min - gain * s.digital_min;
      double* x = out.samples[c].data() + static_cast<size_t>(r) * per_record;
      for (size_t i = 0; i < per_record; ++i, p += bytes) {
        const double d = stored_sample(p, s.sample_type);
        x[i] = (d >= s.digital_min && d <= s.digital_max)  // false for NaN too
                   ? offset + gain * d
                   : std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  return out;
}

}  // namespace myofem::io
