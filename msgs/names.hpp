#pragma once
// The rule for a <muscle> or <stream> path element of the contract's topic names. Header-only
// and free of DDS, so config readers outside msgs/ check names by the same rule.

#include <string_view>

namespace myofem::msgs {

/// True for 1..64 of [A-Za-z0-9_], other than "emg" and "muscles" (the contract's own path
/// elements under rt/myofem/). No '-': Cyclone refuses a topic name holding one ("Bad
/// Parameter"), as the DDS spec's TOPICNAME rule says.
inline bool valid_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return name != "emg" && name != "muscles";
}

/// valid_name's rule in words, for messages.
inline constexpr const char* kNameRule = "1..64 of A-Z a-z 0-9 _";

}  // namespace myofem::msgs
