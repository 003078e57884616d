#pragma once
// The one piece of code that turns a stream of EMG samples, and a driven muscle's motion, into a
// muscle's steps. `myofemd simulate`, the paper's experiments, the benchmarks and the daemon's
// step loop all step their muscle through a MuscleDriver, so that a live run equals the offline
// run by construction: the same samples (rounded to float32, the wire's precision) through the
// same EMG chain to the same steps (SampleSchedule), each driven attachment at the same motion
// sample (MotionTrack), whoever brings the samples and whenever they come.
//
// What the driver does not decide is when: the offline runner feeds a file as fast as it can;
// the daemon feeds its queue and asks StepTiming whether a due step is taken, skipped to catch
// up, or replaced by wall-clock steps while the stream is silent.
//
// The driver's whole state is a copyable value (DriverState): save() and restore() resume a run
// bit for bit, in this driver or another of the same muscle and configs.

#include <cstdint>
#include <span>

#include "emg/emg_excitation.hpp"
#include "sim/motion_track.hpp"
#include "sim/muscle_simulator.hpp"
#include "sim/sample_schedule.hpp"

namespace myofem {

/// Everything a MuscleDriver's next steps depend on besides its muscle and configs.
struct DriverState {
  SimulatorState simulator;
  EmgExcitation chain;      ///< the filters' memory and the MVC
  double excitation = 0;    ///< the chain's output after the last sample fed
  SampleSchedule schedule;  ///< the timeline and where the due step is on it
  MotionTrack motion;       ///< the driven attachments' samples so far
};

class MuscleDriver {
 public:
  /// A muscle at rest, its EMG chain at rest, for a stream of `sample_rate_hz` (Hz); no
  /// timeline begun. @throws std::invalid_argument as MuscleSimulator and EmgExcitation do.
  MuscleDriver(const MuscleDefinition& muscle, const SimulatorConfig& config,
               const EmgFilterParams& emg, double sample_rate_hz);

  /// A new timeline whose sample 0 is at `anchor_ns` (source clock): the chain starts from
  /// rest and the excitation from 0; the muscle goes on from its state (a restarted stream).
  void begin_timeline(int64_t anchor_ns);
  /// The timeline's next EMG sample (V, as the wire carries it) into the chain. Does not
  /// allocate.
  void feed(float sample) {
    excitation_ = chain_.step(sample);
    schedule_.sample_fed();
  }
  /// Feeds `samples` from index `next` until the due step has all of its own or they run out;
  /// returns the index of the next sample not fed. Each is rounded to float32 first.
  size_t feed_until_due(std::span<const double> samples, size_t next);
  /// The due step has every sample it takes (a later sample belongs to a later step).
  bool step_due() const { return schedule_.step_due(); }
  /// Source time (ns) of the due step's end: its state's stamp, its motion sample's time.
  int64_t due_end_ns() const { return schedule_.due_end_ns(); }

  /// Takes the due step: a driven muscle's attachments at the motion track's change for its
  /// end, the excitation of the samples fed. Does not allocate.
  const MuscleOutputs& step();
  /// Takes the due step with the driven attachments at `motion` (m or rad, as set_motion) in
  /// place of the track's: for a host that gives several muscles one motion (a limb: its one
  /// angle track, or its free joint's dynamics). Does not allocate.
  const MuscleOutputs& step_at(double motion);
  /// Skips the due step (a real-time host catching up): its clock and motion advance, nothing
  /// is simulated. Does not allocate.
  void skip_step();
  /// A step outside the timeline with zero excitation (a host whose stream fell silent steps
  /// on the wall clock); the motion holds. Does not allocate.
  const MuscleOutputs& step_without_stream() { return sim_.step(0.0); }
  /// Advances the clock by `steps` steps outside the timeline without simulating them.
  void skip_without_stream(long steps) { sim_.skip(steps); }

  /// The muscle and the chain back to rest (the motion track keeps its samples and reference);
  /// the next timeline starts afresh.
  void reset();
  /// Replaces the MVC (signal units). @throws std::invalid_argument unless mvc > 0.
  void set_mvc(double mvc) { chain_.set_mvc(mvc); }
  /// MuscleSimulator::set_activation_override.
  void set_activation_override(double a) { sim_.set_activation_override(a); }

  /// The driven attachments' motion: a host pushes its samples here (MotionTrack's rules) before
  /// a step that needs them. Ignored unless the muscle has driven attachments.
  MotionTrack& motion() { return motion_; }
  const MotionTrack& motion() const { return motion_; }
  bool driven() const { return driven_; }

  /// The driver as it is (allocates; not for a real-time step), and back to it (refactorising
  /// the preconditioner it names): the steps after restore() repeat those after save() bit for
  /// bit. @throws std::invalid_argument for a state of another muscle or stream rate.
  DriverState save() const;
  void restore(const DriverState& state);

  MuscleSimulator& simulator() { return sim_; }
  const MuscleSimulator& simulator() const { return sim_; }
  const SampleSchedule& schedule() const { return schedule_; }
  /// The excitation the due step would take (the chain's output after the last sample).
  double excitation() const { return excitation_; }

 private:
  MuscleSimulator sim_;
  EmgExcitation chain_;
  SampleSchedule schedule_;
  MotionTrack motion_;
  double excitation_ = 0;
  bool driven_ = false;
};

}  // namespace myofem
