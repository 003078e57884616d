// EDF writing (Kemp et al. 1992, https://www.edfplus.info/specs/edf.html): a fixed-width ASCII
// header and 16-bit little-endian data records. Read back by the project's reader in the tests,
// which libbiosig cross-checks (biosig_records_test).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "formats/emg_recording.hpp"

namespace myofem::io {
namespace {

// `s` left-aligned in exactly `width` characters (EDF fields are space-padded ASCII).
std::string field(const std::string& s, size_t width) {
  std::string out = s.substr(0, width);
  out.resize(width, ' ');
  return out;
}

// A number in at most 8 characters, as precise as fits.
std::string number8(double v) {
  char buf[32];
  for (int digits = 8; digits >= 1; --digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::string(buf).size() <= 8) return field(buf, 8);
  }
  throw std::runtime_error("EDF: " + std::to_string(v) + " does not fit 8 characters");
}

}  // namespace

void write_emg_edf(const std::string& path, const EmgRecording& rec, int samples_per_record) {
  const double fs = rec.sample_rate_hz;
  if (samples_per_record == 0 && (!(fs >= 1) || std::abs(fs - std::round(fs)) > 1e-9))
    throw std::runtime_error(path + ": EDF needs a whole number of samples per 1 s record (" +
                             std::to_string(fs) + " Hz)");
  if (samples_per_record < 0) throw std::runtime_error(path + ": samples per record must be > 0");
  const size_t n = rec.sample_count(), ns = rec.data.size();
  if (n == 0 || ns == 0) throw std::runtime_error(path + ": nothing to write");
  const size_t per_record = samples_per_record > 0 ? static_cast<size_t>(samples_per_record)
                                                   : static_cast<size_t>(std::llround(fs));
  const size_t records = (n + per_record - 1) / per_record;
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f << field("0", 8) << field("X X X X", 80) << field("Startdate X X X myofem", 80)
    << field("01.01.00", 8) << field("00.00.00", 8) << field(std::to_string(256 * (ns + 1)), 8)
    << field("", 44) << field(std::to_string(records), 8)
    << number8(static_cast<double>(per_record) / fs) << field(std::to_string(ns), 4);
  std::vector<double> peak_uv(ns);
  for (size_t c = 0; c < ns; ++c) {
    double m = 0;
    for (double x : rec.data[c]) m = std::max(m, std::abs(x));
    // uV; rounded up to what 8 characters hold, never 0.
    peak_uv[c] = std::stod(number8(std::max(m * 1e6 * 1.0001, 1e-3)));
    if (peak_uv[c] < m * 1e6) peak_uv[c] = std::stod(number8(peak_uv[c] * 1.01));
  }
  for (size_t c = 0; c < ns; ++c) f << field(rec.channels[c], 16);
  for (size_t c = 0; c < ns; ++c) f << field("surface EMG electrode", 80);
  for (size_t c = 0; c < ns; ++c) f << field("uV", 8);
  for (size_t c = 0; c < ns; ++c) f << number8(-peak_uv[c]);
  for (size_t c = 0; c < ns; ++c) f << number8(peak_uv[c]);
  for (size_t c = 0; c < ns; ++c) f << field("-32767", 8);
  for (size_t c = 0; c < ns; ++c) f << field("32767", 8);
  for (size_t c = 0; c < ns; ++c) f << field("", 80);
  for (size_t c = 0; c < ns; ++c) f << field(std::to_string(per_record), 8);
  for (size_t c = 0; c < ns; ++c) f << field("", 32);
  for (size_t r = 0; r < records; ++r) {
    for (size_t c = 0; c < ns; ++c) {
      for (size_t i = r * per_record; i < (r + 1) * per_record; ++i) {
        const double x = i < n ? rec.data[c][i] * 1e6 : 0.0;
        const long d = std::clamp(std::lround(x / peak_uv[c] * 32767.0), -32767L, 32767L);
        const auto v = static_cast<uint16_t>(static_cast<int16_t>(d));
        const char bytes[2] = {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
        f.write(bytes, 2);
      }
    }
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace myofem::io
