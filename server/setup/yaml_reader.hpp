#pragma once
// Strict reading of YAML config sections: every key checked against the accepted ones, every
// value against its type, and every error "FILE:LINE: what" naming the key. Records the line of
// each key path it sees, so later range checks can name the line too.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "formats/file_limits.hpp"
#include "setup/key_log.hpp"

namespace myofem::io {

class YamlReader {
 public:
  /// `log`, when given, records every key a section accepts and, for each key read, its type
  /// and (when absent) the default it kept.
  YamlReader(std::string path, std::map<std::string, int>* lines, KeyLog* log = nullptr)
      : path_(std::move(path)), lines_(lines), log_(log) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  }

  // A map section: checks its keys against `allowed`.
  YAML::Node section(const YAML::Node& parent, const std::string& name, const std::string& path,
                     const std::set<std::string>& allowed) {
    if (log_)
      for (const std::string& key : allowed) log_->keys[path + "." + key];
    const YAML::Node n = parent[name];
    if (!n) return n;
    if (!n.IsMap()) fail(n, "'" + path + "' must be a map of keys");
    (*lines_)[path] = n.Mark().line + 1;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + path + "." + key + "' (accepted: " + list + ")");
      }
      (*lines_)[path + "." + key] = kv.first.Mark().line + 1;
    }
    return n;
  }

  template <typename T>
  void get(const YAML::Node& sec, const std::string& key, const std::string& path, T* out,
           const char* type) {
    const bool absent = !sec || !sec[key];
    if (log_) note(path + "." + key, type, absent, *out);
    if (absent) return;
    const YAML::Node v = sec[key];
    try {
      if (!v.IsScalar()) throw YAML::BadConversion(v.Mark());
      *out = v.as<T>();
    } catch (const YAML::BadConversion&) {
      fail(v, "'" + path + "." + key + "' must be " + type);
    }
  }
  void number(const YAML::Node& s, const std::string& k, const std::string& p, double* out) {
    get(s, k, p, out, "a number");
  }
  void integer(const YAML::Node& s, const std::string& k, const std::string& p, int* out) {
    get(s, k, p, out, "an integer");
  }
  void boolean(const YAML::Node& s, const std::string& k, const std::string& p, bool* out) {
    get(s, k, p, out, "true or false");
  }
  /// `sec[key]` as [x, y, z], three finite numbers, required (its absence is an error at
  /// `sec`); `unit` ("m", "m/s^2", "file units"; may be empty) goes into the messages.
  std::array<double, 3> triple(const YAML::Node& sec, const std::string& key,
                               const std::string& path, const std::string& unit) {
    const std::string name = "'" + path + "." + key + "'";
    const std::string in = unit.empty() ? "" : " (" + unit + ")";
    const YAML::Node n = sec[key];
    if (!n) fail(sec, name + " is required: [x, y, z]" + in);
    if (!n.IsSequence() || n.size() != 3) fail(n, name + " must be [x, y, z]" + in);
    std::array<double, 3> v{};
    for (size_t i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::BadConversion&) {
        fail(n, name + " must be three numbers" + in);
      }
      if (!std::isfinite(v[i])) fail(n, name + " must be finite" + in);
    }
    return v;
  }
  /// A required list of one or more non-empty names.
  std::vector<std::string> names(const YAML::Node& sec, const std::string& key,
                                 const std::string& path) {
    const YAML::Node n = sec[key];
    if (!n || !n.IsSequence() || n.size() == 0)
      fail(n ? n : sec, "'" + path + "." + key + "' must be a list of names");
    std::vector<std::string> out;
    for (const auto& v : n) {
      if (!v.IsScalar() || v.Scalar().empty()) fail(v, "'" + path + "." + key + "' holds names");
      out.push_back(v.Scalar());
    }
    return out;
  }
  std::string choice(const YAML::Node& s, const std::string& k, const std::string& p,
                     const std::string& def, const std::set<std::string>& allowed) {
    std::string v = def;
    get(s, k, p, &v, "a string");
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (log_) log_->keys[p + "." + k].type = "one of " + list;
    if (!allowed.count(v)) fail(s[k], "'" + p + "." + k + "' = '" + v + "': accepted are " + list);
    return v;
  }

 private:
  template <typename T>
  void note(const std::string& key, const char* type, bool absent, const T& value) {
    KeyLog::Key& k = log_->keys[key];
    k.type = type;
    if (!absent) return;
    k.defaulted = true;
    if constexpr (std::is_same_v<T, bool>) {
      k.default_value = value ? "true" : "false";
    } else if constexpr (std::is_arithmetic_v<T>) {
      std::ostringstream text;
      text << std::setprecision(12) << value;  // 12 digits: 0.1 prints as 0.1, not 0.1000...01
      k.default_value = text.str();
    } else {
      k.default_value = value;
    }
  }

  std::string path_;
  std::map<std::string, int>* lines_;
  KeyLog* log_;
};

/// A config larger than this is refused before it is parsed: the largest real one (a muscle
/// with its regions and attachments inline) is a few KB, and yaml-cpp took 1.5 GB and more
/// than 10 s over a 50 MB file before anything could look at it.
inline constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;
/// ... and one holding more values than this (keys, scalars, aliases each counted once per
/// use): aliases to aliases can make a small file expand without bound.
inline constexpr long kMaxConfigValues = 100000;

/// Refuses a key given twice in one map (yaml-cpp keeps both, and a lookup silently takes the
/// first) and a key that is not a scalar, anywhere below `node`, and more than
/// kMaxConfigValues values in all. `where` is
/// the node's key path ("" at the root), `seen` the values counted so far.
/// @throws std::runtime_error "FILE:LINE: 'a.b' given twice (first at line N)" or
///   "FILE:LINE: more than 100000 values".
inline void refuse_duplicate_keys(const std::string& path, const YAML::Node& node,
                                  const std::string& where, long* seen) {
  if (++*seen > kMaxConfigValues) {
    throw std::runtime_error(path + ":" + std::to_string(node.Mark().line + 1) + ": more than " +
                             std::to_string(kMaxConfigValues) +
                             " values (aliases counted at each use): not a config");
  }
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      // A map or list as a key ("? a: 1", "{[1, 2]: x}") is YAML, but no config has one; refused
      // here, every key the readers look at later is a plain word.
      if (!kv.first.IsScalar()) {
        throw std::runtime_error(path + ":" + std::to_string(line) + ": a key under '" +
                                 (where.empty() ? "(top)" : where) +
                                 "' is a map or a list: keys are plain words");
      }
      const std::string key = kv.first.Scalar();
      const std::string key_path = where.empty() ? key : where + "." + key;
      const auto [first, fresh] = first_line.emplace(key, line);
      if (!fresh) {
        throw std::runtime_error(path + ":" + std::to_string(line) + ": '" + key_path +
                                 "' given twice (first at line " + std::to_string(first->second) +
                                 ")");
      }
      refuse_duplicate_keys(path, kv.second, key_path, seen);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuse_duplicate_keys(path, node[i], where + "[" + std::to_string(i) + "]", seen);
  }
}

/// Loads `path` as a YAML map. @throws std::runtime_error "FILE: cannot open", "FILE: N bytes:
/// larger than any config (at most 1048576)", "FILE:LINE: YAML syntax: ...", "FILE:1: the
/// config must be a map of sections", or refuse_duplicate_keys's errors.
inline YAML::Node load_yaml_map(const std::string& path) {
  checked_file_size(path, kMaxConfigBytes, "config");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open for reading");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ":1: the config must be a map of sections");
  long values = 0;
  refuse_duplicate_keys(path, root, "", &values);
  return root;
}

/// A file a config names, relative to the folder `dir` (an absolute name as it is).
inline std::string resolve_in(const std::string& dir, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(dir) / p).lexically_normal().string();
}

/// The same, relative to the folder of the config file `config_path`; "" (none given) stays "".
inline std::string resolve_beside(const std::string& config_path, const std::string& name) {
  if (name.empty()) return name;
  return resolve_in(std::filesystem::path(config_path).parent_path().string(), name);
}

/// Rethrows a validator's message as "FILE:LINE: message", the line that of the longest key
/// path in `lines` that the message names (1 when it names none).
[[noreturn]] inline void fail_at_key(const std::string& path,
                                     const std::map<std::string, int>& lines,
                                     const std::exception& e) {
  const std::string msg = e.what();
  std::string best;
  for (const auto& [key, line] : lines)
    if (key.size() > best.size() && msg.find(key) != std::string::npos) best = key;
  const int line = best.empty() ? 1 : lines.at(best);
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + msg);
}

}  // namespace myofem::io
