#pragma once
// Whether a command that arrived for a hosted muscle is accepted, decided on arrival by the
// reception thread (a refused one is answered at once and never reaches the step loop). Pure,
// so that every rule has a test and the handler can be fuzzed.

#include <string>
#include <vector>

namespace myofem::daemon {

/// A command's fields as they came off the wire.
struct CommandRequest {
  int kind = 0;                   ///< myofem_msg_dds__CommandKind_ value
  double value = 0;               ///< SET_MVC: V; ACTIVATION_OVERRIDE: 0..1, negative off
  const char* channel = nullptr;  ///< SET_MVC: the channel it means (may be null)
};

/// What the muscle is driven by, for SET_MVC's channel.
struct CommandScope {
  std::string muscle;               ///< its name
  std::string stream;               ///< its EMG stream
  int channel = 0;                  ///< its channel in that stream
  std::vector<std::string> labels;  ///< the stream's channel labels (may be empty)
};

/// "" when `c` is accepted, else why not, in words for the client's reply: a kind outside
/// RESET..ACTIVATION_OVERRIDE, a non-finite value, SET_MVC not > 0 or naming another channel
/// (accepted: none, the channel's index, or its label), ACTIVATION_OVERRIDE above 1.
std::string command_refusal(const CommandRequest& c, const CommandScope& scope);

/// A command to a host of several muscles (a limb `host`, each muscle's scope in its order):
/// "" and the muscle it is for in `*muscle` (0 for those meant for the whole host), or why it
/// is refused: command_refusal's reasons, and a SET_MVC that names no channel or one no muscle
/// of the host is driven by (the reply lists theirs). One scope: command_refusal alone.
std::string command_route(const CommandRequest& c, const std::vector<CommandScope>& scopes,
                          const std::string& host, size_t* muscle);

}  // namespace myofem::daemon
