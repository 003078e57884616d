#pragma once
// A record of the keys a config reader accepts, and the defaults it keeps.

#include <map>
#include <string>

namespace myofem::io {

/// What a reader accepts, key by key, recorded as it reads (YamlReader's `log`). The
/// configuration reference (docs/daemon.md) is checked against it by a test, so a key the
/// readers accept cannot go undocumented and a documented default cannot drift from the code's.
struct KeyLog {
  struct Key {
    std::string type;           ///< "a number", "an integer", ...; "" for a key no get() read
    std::string default_value;  ///< the value the reader kept when the config left the key out
    bool defaulted = false;     ///< default_value is known (the key was read while absent)
  };
  std::map<std::string, Key> keys;  ///< by key path as the reader names it ("fem.step_s")
};

}  // namespace myofem::io
