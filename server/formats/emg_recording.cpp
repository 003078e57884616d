#include "formats/emg_recording.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "formats/biosig_header.hpp"
#include "formats/biosig_records.hpp"
#include "formats/file_limits.hpp"

namespace myofem::io {

int EmgRecording::channel(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  std::string list;
  for (const auto& c : channels) list += (list.empty() ? "" : ", ") + c;
  throw std::invalid_argument(source + ": no channel '" + name + "'; channels are: " + list);
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string sample_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

EmgRecording read_emg_csv(const std::string& path) {
  checked_file_size(path, kMaxRecordingFileBytes, "EMG recording");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  auto fail = [&](int line, const std::string& what) -> void {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  };
  EmgRecording rec;
  rec.source = path;
  std::string line;
  int n = 0;
  if (!std::getline(in, line)) fail(1, "empty file: expected a header 'time_s,<channel>...'");
  ++n;
  const auto header = split(line);
  if (header.size() < 2 || header[0] != "time_s")
    fail(1, "header must be 'time_s,<channel>...' (got '" + line.substr(0, 80) + "')");
  if (header.size() - 1 > static_cast<size_t>(kMaxRecordingChannels))
    fail(1, std::to_string(header.size() - 1) + " channels: accepted are at most " +
                std::to_string(kMaxRecordingChannels));
  rec.channels.assign(header.begin() + 1, header.end());
  for (const auto& c : rec.channels)
    if (c.empty()) fail(1, "empty channel name in the header");
  rec.data.assign(rec.channels.size(), {});
  std::vector<double> times;
  std::int64_t samples = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    if (cells.size() != header.size())
      fail(n, std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || end != cells[c].c_str() + cells[c].size())
        fail(n, "cell " + std::to_string(c + 1) + " ('" + cells[c] + "', column " + header[c] +
                    ") is not a number");
      if (c == 0) {
        if (!std::isfinite(v)) fail(n, "time is not finite");
        if (!times.empty() && !(v > times.back()))
          fail(n, "time " + cells[c] + " s does not increase (previous " +
                      std::to_string(times.back()) + " s)");
        times.push_back(v);
      } else if (std::isnan(v)) {
        ++rec.nan_samples;
        rec.data[c - 1].push_back(0.0);
      } else if (!(std::abs(v) <= kMaxSampleCounts)) {
        fail(n, "sample " + cells[c] + " (column " + header[c] + ") " +
                    (std::isinf(v) ? "is not finite" : "is beyond any amplifier's range") +
                    ": accepted are |x| <= " + sample_text(kMaxSampleCounts) +
                    " (a 32-bit converter's full scale in counts; in volts no amplifier "
                    "passes " +
                    sample_text(kMaxSampleVolts) + " V), or nan for a dropout");
      } else {
        rec.data[c - 1].push_back(v);
      }
    }
    samples += static_cast<std::int64_t>(rec.channels.size());
    if (samples > kMaxRecordingSamples)
      fail(n, "more than " + std::to_string(kMaxRecordingSamples) +
                  " samples: more than a recording may hold; split it");
  }
  if (times.size() < 2) fail(n, "fewer than 2 samples");
  const double dt = (times.back() - times.front()) / (times.size() - 1);
  for (size_t i = 1; i < times.size(); ++i)
    if (std::abs(times[i] - times[i - 1] - dt) > 0.01 * dt)
      throw std::runtime_error(path + ": uneven sampling: interval " +
                               std::to_string(times[i] - times[i - 1]) + " s before sample " +
                               std::to_string(i) + " (mean " + std::to_string(dt) +
                               " s); resample to a constant rate first");
  rec.sample_rate_hz = 1.0 / dt;
  rec.start_time_s = times.front();
  rec.units.assign(rec.channels.size(), "");  // a CSV states no unit
  return rec;
}

EmgRecording read_emg_biosig(const std::string& path) {
  const BiosigHeader header = read_biosig_header(path);
  SignalBlock block = read_biosig_signals(path, header);
  EmgRecording rec;
  rec.source = path;
  rec.sample_rate_hz = block.sample_rate_hz;
  const size_t per_record = static_cast<size_t>(header.samples_per_record[0]);
  for (size_t c = 0; c < block.samples.size(); ++c) {
    const std::string& label = block.labels[c];
    rec.channels.push_back(label.empty() ? "ch" + std::to_string(c + 1) : label);
    const bool in_volts = block.volts_per_unit[c] > 0;
    rec.units.push_back(in_volts ? "V" : header.scales[c].unit);
    const double scale = in_volts ? block.volts_per_unit[c] : 1.0;
    const double limit = in_volts ? kMaxSampleVolts : kMaxSampleCounts;
    std::vector<double>& ch = block.samples[c];
    for (size_t i = 0; i < ch.size(); ++i) {
      const double v = ch[i] * scale;
      if (std::isnan(v)) {
        ++rec.nan_samples;
        ch[i] = 0.0;
      } else if (!(std::abs(v) <= limit)) {
        throw std::runtime_error(
            path + ": record " + std::to_string(i / per_record + 1) + ", channel " +
            std::to_string(c + 1) + " '" + rec.channels.back() + "', sample " +
            std::to_string(i % per_record + 1) + ": " + sample_text(v) + (in_volts ? " V" : "") +
            " is beyond any amplifier's range (accepted: |x| <= " + sample_text(limit) +
            (in_volts ? " V, no biopotential amplifier's input range reaches it)"
                      : ", a 32-bit converter's full scale in counts)"));
      } else {
        ch[i] = v;
      }
    }
    rec.data.push_back(std::move(ch));
  }
  return rec;
}

EmgRecording read_emg(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".csv" || ext == ".CSV") return read_emg_csv(path);
  return read_emg_biosig(path);
}

void to_volts(EmgRecording* rec, double volts_per_unit) {
  if (!(volts_per_unit > 0 && volts_per_unit <= 1))
    throw std::runtime_error(rec->source + ": volts per unit " + sample_text(volts_per_unit) +
                             ": accepted (0, 1] V per file unit (an amplifier's gain)");
  if (channels_not_in_volts(*rec).empty())
    throw std::runtime_error(rec->source +
                             ": every channel is in volts already (the file says so); a volts "
                             "per unit applies to files in ADC counts or of unstated unit");
  rec->units.resize(rec->channels.size());  // a recording built in code states no units
  for (size_t c = 0; c < rec->data.size(); ++c) {
    if (rec->units[c] == "V") continue;
    for (size_t i = 0; i < rec->data[c].size(); ++i) {
      double& v = rec->data[c][i];
      v *= volts_per_unit;
      if (!(std::abs(v) <= kMaxSampleVolts))
        throw std::runtime_error(
            rec->source + ": channel " + std::to_string(c + 1) + " '" + rec->channels[c] +
            "', sample " + std::to_string(i + 1) + " is " + sample_text(v) + " V at " +
            sample_text(volts_per_unit) + " V per unit, beyond any amplifier's range (|x| <= " +
            sample_text(kMaxSampleVolts) + " V): the volts per unit is too large");
    }
    rec->units[c].assign(1, 'V');  // (= "V" trips GCC 12's -Wrestrict false positive)
  }
}

std::string channels_not_in_volts(const EmgRecording& rec) {
  std::string s;
  for (size_t c = 0; c < rec.channels.size(); ++c) {
    if (c < rec.units.size() && rec.units[c] == "V") continue;
    const std::string unit = c < rec.units.size() ? rec.units[c] : "";
    if (!s.empty()) s.append(", ");
    s.append(std::to_string(c + 1)).append(" '").append(rec.channels[c]).append("' in ");
    s.append(unit.empty() ? std::string("an unstated unit") : "'" + unit + "'");
  }
  return s;
}

void write_emg_csv(const std::string& path, const EmgRecording& rec) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "time_s";
  for (const auto& c : rec.channels) out << ',' << c;
  out << '\n';
  char buf[64];
  for (size_t i = 0; i < rec.sample_count(); ++i) {
    std::snprintf(buf, sizeof buf, "%.6f", rec.start_time_s + i / rec.sample_rate_hz);
    out << buf;
    for (const auto& ch : rec.data) {
      std::snprintf(buf, sizeof buf, ",%.6g", ch[i]);
      out << buf;
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace myofem::io
