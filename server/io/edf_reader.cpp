#include "io/edf_reader.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace myofem::io {
namespace {

// A little-endian two's-complement sample of `bytes` bytes (2: EDF, 3: BDF).
double digital_sample(const unsigned char* p, int bytes) {
  std::uint32_t u = 0;
  for (int b = 0; b < bytes; ++b) u |= static_cast<std::uint32_t>(p[b]) << (8 * b);
  const std::uint32_t sign = std::uint32_t{1} << (8 * bytes - 1);
  return static_cast<double>(static_cast<std::int32_t>(u ^ sign) - static_cast<std::int32_t>(sign));
}

}  // namespace

double volts_per_unit(const std::string& unit) {
  if (unit == "V") return 1.0;
  if (unit == "mV") return 1e-3;
  if (unit == "uV" || unit == "\xc2\xb5V" || unit == "\xb5V") return 1e-6;
  if (unit == "nV") return 1e-9;
  if (unit == "kV") return 1e3;
  return 0.0;
}

SignalBlock read_edf_signals(const std::string& path, const BiosigHeader& h) {
  const int sample_bytes = h.format == BiosigHeader::Format::kBdf ? 3 : 2;
  const size_t ns = static_cast<size_t>(h.signals);
  const size_t per_record = static_cast<size_t>(h.samples_per_record[0]);
  SignalBlock out;
  out.sample_rate_hz = static_cast<double>(per_record) / h.record_seconds;
  out.labels = h.labels;
  out.samples.assign(ns, std::vector<double>(per_record * static_cast<size_t>(h.records)));
  for (const auto& s : h.scales) out.volts_per_unit.push_back(volts_per_unit(s.unit));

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
      const double gain = (s.physical_max - s.physical_min) / (s.digital_max - s.digital_min);
      double* x = out.samples[c].data() + static_cast<size_t>(r) * per_record;
      for (size_t i = 0; i < per_record; ++i, p += sample_bytes) {
        const double d = digital_sample(p, sample_bytes);
        x[i] = (d < s.digital_min || d > s.digital_max)
                   ? std::numeric_limits<double>::quiet_NaN()
                   : (d - s.digital_min) * gain + s.physical_min;
      }
    }
  }
  return out;
}

}  // namespace myofem::io
