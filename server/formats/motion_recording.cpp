#include "formats/motion_recording.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "formats/file_limits.hpp"

namespace myofem::io {
namespace {

// Samples must be this even: each interval within 1 % of the mean (as EMG recordings).
constexpr double kEvenTolerance = 0.01;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Cells of a CSV row (comma-separated) or a storage row (tabs or spaces).
std::vector<std::string> cells_of(const std::string& line, bool storage) {
  std::vector<std::string> cells;
  if (storage) {
    std::istringstream s(line);
    std::string cell;
    while (s >> cell) cells.push_back(cell);
    return cells;
  }
  std::istringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool is_storage(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".sto" || ext == ".mot";
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A storage header's count, `key=N` (OpenSim 4) or `key N` (older .mot: datarows,
// datacolumns); -1 when `t` is not that key's line.
long header_count(const std::string& t, const std::string& key) {
  if (t.rfind(key, 0) != 0 || t.size() == key.size()) return -1;
  const char sep = t[key.size()];
  if (sep != '=' && sep != ' ' && sep != '\t') return -1;
  const std::string n = trim(t.substr(key.size() + 1));
  long v = -1;
  const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), v);
  return ec == std::errc() && end == n.data() + n.size() && v >= 0 ? v : -2;  // -2: not a count
}

// Why `v` (in the unit the attachment takes) is refused for `kind`, or "" when it is not.
std::string out_of_bounds(double v, MotionKind kind) {
  char b[160];
  if (kind == MotionKind::kLength && !(v > 0 && v <= kMaxMotionValue)) {
    std::snprintf(b, sizeof b, "a muscle-tendon length of %g m: accepted (0, %g] m", v,
                  kMaxMotionValue);
    return b;
  }
  if (!(std::abs(v) <= kMaxMotionValue)) {
    std::snprintf(b, sizeof b, "%g %s: accepted |value| <= %g (m of length, rad of angle)", v,
                  kind == MotionKind::kAngle ? "rad" : "m or rad", kMaxMotionValue);
    return b;
  }
  return "";
}

}  // namespace

MotionRecording read_motion(const std::string& path, const std::string& column, MotionKind kind) {
  checked_file_size(path, kMaxRecordingFileBytes, "motion recording");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  const auto fail = [&](int line, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  };
  const bool storage = is_storage(path);
  MotionRecording rec;
  rec.source = path;
  std::string line;
  int n = 0;
  long rows_said = -1, columns_said = -1;  // the storage header's nRows and nColumns
  int rows_line = 0, columns_line = 0;
  if (storage) {
    // OpenSim's header: a name, version, nRows, nColumns, inDegrees, ..., endheader.
    bool ended = false;
    while (std::getline(in, line)) {
      ++n;
      const std::string t = trim(line);
      if (t == "endheader") {
        ended = true;
        break;
      }
      if (t == "inDegrees=yes") rec.in_degrees = true;
      for (const char* key : {"nRows", "datarows"})
        if (const long v = header_count(t, key); v != -1) {
          if (v < 0) fail(n, "'" + t + "': " + key + " must be a whole number of rows");
          rows_said = v;
          rows_line = n;
        }
      for (const char* key : {"nColumns", "datacolumns"})
        if (const long v = header_count(t, key); v != -1) {
          if (v < 0) fail(n, "'" + t + "': " + key + " must be a whole number of columns");
          columns_said = v;
          columns_line = n;
        }
    }
    if (!ended) fail(n, "no 'endheader' line: not an OpenSim storage file (.sto, .mot)");
    do {
      if (!std::getline(in, line)) fail(n, "no column labels after 'endheader'");
      ++n;
    } while (trim(line).empty());
  } else if (!std::getline(in, line)) {
    fail(1, "empty file: expected a header 'time_s,<column>...'");
  } else {
    ++n;
  }
  const std::vector<std::string> labels = cells_of(line, storage);
  const std::string time_label = storage ? "time" : "time_s";
  if (labels.size() < 2 || labels[0] != time_label)
    fail(n, "the header must start with '" + time_label + "' and name at least one column");
  if (columns_said >= 0 && columns_said != static_cast<long>(labels.size()))
    fail(columns_line, "the header says " + std::to_string(columns_said) +
                           " columns, the labels (line " + std::to_string(n) + ") name " +
                           std::to_string(labels.size()));
  size_t pick = 0;
  std::string list;
  for (size_t i = 1; i < labels.size(); ++i) {
    list += (list.empty() ? "" : ", ") + labels[i];
    if (labels[i] == column) pick = i;
  }
  if (column.empty() && labels.size() == 2) pick = 1;
  if (pick == 0)
    fail(n, (column.empty() ? std::string("several columns: name one (--motion-column)")
                            : "no column '" + column + "'") +
                "; columns are: " + list);
  rec.column = labels[pick];
  if (!storage && ends_with(rec.column, "_deg")) rec.in_degrees = true;
  // Not told: the column's unit suffix says what it is (mtu_length_m, elbow_rad, knee_deg).
  if (kind == MotionKind::kAny && ends_with(rec.column, "_m")) kind = MotionKind::kLength;
  if (kind == MotionKind::kAny && (ends_with(rec.column, "_rad") || ends_with(rec.column, "_deg")))
    kind = MotionKind::kAngle;

  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty()) continue;
    const std::vector<std::string> cells = cells_of(line, storage);
    if (cells.size() != labels.size())
      fail(n, std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(labels.size()));
    double t = 0, v = 0;
    for (size_t i : {size_t{0}, pick}) {
      const std::string& c = cells[i];
      double x = 0;
      const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), x);
      if (ec != std::errc() || end != c.data() + c.size() || !std::isfinite(x))
        fail(n, "'" + c + "' in column '" + labels[i] + "' is not a finite number");
      (i == 0 ? t : v) = x;
    }
    if (!rec.time_s.empty() && !(t > rec.time_s.back()))
      fail(n, "time " + cells[0] + " s does not follow the previous row's (times must increase)");
    if (static_cast<long long>(rec.time_s.size()) >= kMaxRecordingSamples)
      fail(n, "more than " + std::to_string(kMaxRecordingSamples) + " samples");
    const double in_unit = rec.in_degrees ? v * (M_PI / 180.0) : v;
    if (const std::string why = out_of_bounds(in_unit, kind); !why.empty())
      fail(n, "column '" + labels[pick] + "': " + why);
    rec.time_s.push_back(t);
    rec.value.push_back(v);
    rec.line.push_back(n);
  }
  if (rows_said >= 0 && rows_said != static_cast<long>(rec.time_s.size()))
    fail(rows_line, "the header says " + std::to_string(rows_said) + " rows, the file has " +
                        std::to_string(rec.time_s.size()));
  if (rec.time_s.size() < 2) fail(n, "fewer than 2 samples: no motion");
  const double mean = rec.sample_interval_s();
  for (size_t i = 1; i < rec.time_s.size(); ++i)
    if (std::abs(rec.time_s[i] - rec.time_s[i - 1] - mean) > kEvenTolerance * mean)
      throw std::runtime_error(
          path + ": samples " + std::to_string(i - 1) + " and " + std::to_string(i) + " are " +
          std::to_string(rec.time_s[i] - rec.time_s[i - 1]) + " s apart, the mean interval " +
          std::to_string(mean) + " s: motion must be evenly sampled (within 1 %)");
  return rec;
}

float MotionRecording::wire_value(size_t i) const {
  return static_cast<float>(in_degrees ? value[i] * (M_PI / 180.0) : value[i]);
}

}  // namespace myofem::io
