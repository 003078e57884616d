#include "myofemd/command_check.hpp"

#include <cmath>

#include "msgs/topics.hpp"

namespace myofem::daemon {
namespace {

// "" or the channel's index or label, as a client names a channel in SET_MVC.
bool names_channel(const std::string& want, const CommandScope& s) {
  if (want.empty() || want == std::to_string(s.channel)) return true;
  return s.channel < static_cast<int>(s.labels.size()) && s.labels[s.channel] == want;
}

}  // namespace

std::string command_refusal(const CommandRequest& c, const CommandScope& scope) {
  if (c.kind < myofem_msg_dds__RESET || c.kind > myofem_msg_dds__ACTIVATION_OVERRIDE)
    return "kind " + std::to_string(c.kind) +
           ": accepted RESET, SET_MVC, PAUSE, RESUME, ACTIVATION_OVERRIDE";
  if (!std::isfinite(c.value)) return "value must be finite";
  if (c.kind == myofem_msg_dds__SET_MVC) {
    if (!(c.value > 0)) return "SET_MVC value (V) must be > 0";
    const std::string channel = c.channel ? c.channel : "";
    if (!names_channel(channel, scope))
      return "muscle '" + scope.muscle + "' is driven by channel " + std::to_string(scope.channel) +
             " of stream '" + scope.stream + "', not '" + channel + "'";
  }
  if (c.kind == myofem_msg_dds__ACTIVATION_OVERRIDE && c.value > 1)
    return "ACTIVATION_OVERRIDE value must be <= 1 (negative: off)";
  return "";
}

std::string command_route(const CommandRequest& c, const std::vector<CommandScope>& scopes,
                          const std::string& host, size_t* muscle) {
  *muscle = 0;
  if (scopes.size() == 1 || c.kind != myofem_msg_dds__SET_MVC)
    return command_refusal(c, scopes.front());
  // A limb: SET_MVC is one muscle's, the one whose channel it names.
  std::string channels;
  for (const CommandScope& s : scopes)
    channels += (channels.empty() ? "" : ", ") + std::to_string(s.channel) + " (" + s.muscle + ")";
  const std::string named = c.channel ? c.channel : "";
  if (named.empty())
    return "SET_MVC on limb '" + host + "' names the channel of one of its muscles: " + channels;
  for (size_t k = 0; k < scopes.size(); ++k)
    if (command_refusal(c, scopes[k]).empty()) {
      *muscle = k;
      return "";
    }
  const std::string why = command_refusal({c.kind, c.value, nullptr}, scopes.front());
  if (!why.empty()) return why;
  return "limb '" + host + "' has no muscle on channel '" + named + "' of stream '" +
         scopes.front().stream + "' (its channels: " + channels + ")";
}

}  // namespace myofem::daemon
