#pragma once
// The YAML configuration of `myofemd run` (config/myofemd.yaml): the muscles a daemon hosts,
// each with the simulation config that defines it (the same file `myofemd simulate` takes, so
// live and offline runs share one definition), the EMG stream and channel that drive it, and
// the daemon's rates, time-model limits and DDS settings. Strict like load_run_config.

#include <map>
#include <string>
#include <vector>

#include "setup/limb_config.hpp"
#include "setup/simulation_config.hpp"

namespace myofem::io {

struct MuscleHostConfig {
  std::string name;        ///< the <muscle> of rt/myofem/<muscle>/...
  RunConfig run;           ///< muscles[i].simulation: mesh, materials, fibers, filters; its step
                           ///< and fem.threads replaced by muscles[i].step_s and .threads
  std::string emg_stream;  ///< the <stream> of rt/myofem/emg/<stream>
  int channel = 0;         ///< channel index in the stream's frames
  int channel_count = 1;   ///< channels the stream's frames must carry
  double sample_rate_hz = 2000;  ///< Hz the stream's frames must carry
  /// Hz the motion stream's frames (rt/myofem/<name>/motion) must carry; read by a muscle with
  /// driven attachments only
  double motion_rate_hz = 100;
  /// Envelope at MVC (signal units): muscles[i].mvc, else the simulation config's emg.mvc
  /// when it is a number, else calibrated from `mvc_calibration` (a recording of an MVC trial
  /// over the simulation config's emg.mvc_window_s).
  double mvc = 0;
  std::string mvc_calibration;  ///< resolved path, or empty
  /// Volts per unit of an mvc_calibration file in ADC counts or of unstated unit (its replay's
  /// --volts-per-unit); 0: the file as it is.
  double mvc_calibration_volts_per_unit = 0;
};

/// A hosted limb (docs/limb.md): its muscles stepped together on one EMG stream, each on its
/// channel, the joint isometric, driven by an angle stream or free, as its config says.
struct LimbHostConfig {
  /// The <limb> of rt/myofem/<limb>/joint, .../command, .../status and, driven, .../motion (an
  /// angle in rad); its muscles publish on their own names, as lone muscles do.
  std::string name;
  /// limbs[i].limb: bodies, hinge, mode, muscles; every muscle's step and fem.threads replaced
  /// by limbs[i].step_s and .threads when given
  LimbConfig limb;
  std::string emg_stream;             ///< the <stream> of rt/myofem/emg/<stream>
  std::vector<std::string> channels;  ///< its frames' channel labels, in order
  double sample_rate_hz = 2000;       ///< Hz the stream's frames must carry
  double motion_rate_hz = 100;        ///< Hz a driven joint's angle frames must carry
  /// Per muscle (V): its simulation config's emg.mvc when a number, else calibrated from
  /// `mvc_calibration`'s channel of its label.
  std::vector<double> mvc;
  std::string mvc_calibration;  ///< resolved path, or empty
  double mvc_calibration_volts_per_unit = 0;
};

struct DaemonConfig {
  std::string path;
  std::vector<MuscleHostConfig> muscles;
  std::vector<LimbHostConfig> limbs;
  double mesh_rate_hz = 60;      ///< SurfaceFrame_ per second of simulation
  double status_rate_hz = 2;     ///< ServerStatus_ per wall second
  double stale_timeout_s = 0.5;  ///< no EMG for this long: step on the wall clock, emg-stale
  double max_lag_s = 0.1;        ///< behind real time by more than this: skip ahead
  double max_gap_s = 1.0;        ///< gaps up to this are filled with zeros; longer: restart
  int max_frame_samples = 4096;  ///< samples per frame (all channels), larger frames rejected
  int queue_frames = 512;        ///< EMG frames buffered per muscle between DDS and stepping
  /// A step whose motion sample has not come waits this long for it (the motion stream still
  /// live), then holds the last pose and says motion-stale
  double motion_wait_s = 0.02;
  /// Live equals offline by construction: a step waits for what it needs (a refreshed factor
  /// that is late, its motion sample while the motion stream is live) and no stream step is
  /// skipped; the waits are counted (ServerStatus_.refresh_waits). false: a real-time mode that
  /// waits for nothing (motion at most motion_wait_s) and reports lateness instead
  /// (late_refreshes, motion_holds, deadline_misses), the run differing from offline from it.
  bool deterministic = true;
  /// SCHED_FIFO step threads and locked memory when permitted. Off by default: on a shared VM
  /// it did not lower the latency tail and locked 530 MB (docs/performance.md, "Real time").
  bool realtime = false;
  std::string log_level = "info";
  uint32_t domain_id = 0;  ///< dds.domain_id
  std::string dds_config;  ///< dds.config: resolved path of a Cyclone XML; empty: none
  std::map<std::string, int> lines;

  /// Rethrows `e` as "FILE:LINE: message" with the line of the key it names.
  [[noreturn]] void fail(const std::exception& e) const;
};

/// Reads the daemon config; relative file names resolve against its folder. Each muscle's
/// simulation config and each limb's config are read too (their errors name that file).
/// Calibrates MVC from mvc_calibration recordings. Every hosted name (muscles, limbs, limbs'
/// muscles) is unique: each is a topic path.
/// @throws std::runtime_error "FILE:LINE: ..." naming the key and what is accepted.
/// `log`, when given, records this file's keys and defaults (not its simulation configs').
DaemonConfig load_daemon_config(const std::string& path, KeyLog* log = nullptr);

}  // namespace myofem::io
