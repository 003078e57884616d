#pragma once
// A limb as data: rigid bodies by name, a hinge between two of them, and muscles whose
// attachments are each on a body. The first hinge's parent is held (the trunk, the upper arm
// on a dynamometer's frame); an attachment on its child turns with the joint angle, so one
// angle moves every muscle's attachments on that body at once.

#include <string>
#include <vector>

#include "emg/emg_excitation.hpp"
#include "limb/hinge.hpp"
#include "sim/muscle_definition.hpp"
#include "sim/muscle_simulator.hpp"

namespace myofem {

/// One muscle of a limb: its definition and simulation config as a lone muscle has them, the
/// body each attachment is on, and the EMG channel that drives it.
struct LimbMuscle {
  MuscleDefinition muscle;
  SimulatorConfig config;
  std::vector<std::string> body_of_attachment;  ///< one per muscle.attachments
  int emg_channel = 0;                          ///< of the limb's EMG stream
  EmgFilterParams emg{};                        ///< its EMG chain, its own MVC
};

struct LimbDefinition {
  std::string name = "limb";
  std::vector<std::string> bodies;  ///< names, each once
  Hinge hinge;
  std::vector<LimbMuscle> muscles;  ///< at least one
};

/// Checks a limb: bodies named once each, the hinge valid and between two of them, at least
/// one muscle, each with a known body per attachment, an insertion on the hinge's child and its
/// origin not (so it crosses the joint), a channel >= 0 and below `channels`, and one step
/// (SimulatorConfig::step) for all: the muscles step together on one clock.
/// @throws std::invalid_argument "limb 'NAME': muscle 'M': attachment 'A': ..." naming it.
void validate_limb(const LimbDefinition& limb, int channels);

/// Muscle `k` as the limb moves it: each attachment on the hinge's child turned with the joint
/// (AttachmentKind::kRotation about the hinge), every other one held.
MuscleDefinition muscle_in_limb(const LimbDefinition& limb, size_t k);

}  // namespace myofem
