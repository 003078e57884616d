#pragma once
// The schema of a myofem recording (a SQLite file written by RecordingWriter for myofem-record,
// read by RecordingReader for myofem-export and myofem-replay, and by sqlite3 or Python's
// sqlite3 without myofem).
// Scalars are typed columns; arrays are little-endian blobs (float32 or uint32). Times are ns.

namespace myofem::clients {

/// 2 added the gap table and server_status.frames_lost, rejected_out_of_range; 3 the
/// motion_frame table, muscle_state.mtu_length_m and mtu_velocity_m_s, and server_status's
/// motion columns; 4 the rest of ServerStatus_ (preconditioner_refreshes, late_refreshes,
/// refresh_waits, deterministic, motion_gaps_filled); 5 the joint_state and joint_muscle tables
/// (a hosted limb's rt/myofem/<limb>/joint). Readers take 1 to 5 (RecordingReader refuses the
/// others, for every reader).
inline constexpr int kRecordingSchemaVersion = 5;
inline constexpr int kOldestReadableSchemaVersion = 1;

inline constexpr const char* kRecordingSchema = R"SQL(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
-- One row per DDS topic recorded.
CREATE TABLE IF NOT EXISTS topic(
  id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, type TEXT NOT NULL);
-- rt/myofem/emg/<stream>: samples float32 channel-interleaved (V).
CREATE TABLE IF NOT EXISTS emg_frame(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, t0_ns INTEGER NOT NULL,
  receive_ns INTEGER NOT NULL, sample_rate_hz REAL NOT NULL, channel_count INTEGER NOT NULL,
  sample_count INTEGER NOT NULL, samples BLOB NOT NULL);
-- rt/myofem/<muscle>/motion: samples float32, m of muscle-tendon length or rad of joint angle.
CREATE TABLE IF NOT EXISTS motion_frame(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, t0_ns INTEGER NOT NULL,
  receive_ns INTEGER NOT NULL, sample_rate_hz REAL NOT NULL, sample_count INTEGER NOT NULL,
  samples BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS emg_stream_info(
  topic_id INTEGER NOT NULL, receive_ns INTEGER NOT NULL, stream TEXT, sample_rate_hz REAL,
  channel_count INTEGER, channel_labels TEXT, units TEXT, device TEXT);
-- rt/myofem/<muscle>/state: one row per simulation step.
CREATE TABLE IF NOT EXISTS muscle_state(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, sim_time_ns INTEGER NOT NULL,
  source_time_ns INTEGER NOT NULL, receive_ns INTEGER NOT NULL,
  excitation REAL, activation REAL, force_n REAL, force_x_n REAL, force_y_n REAL,
  force_z_n REAL, contractile_force_n REAL, ce_strain_mean REAL, ce_strain_min REAL,
  ce_strain_max REAL, ce_strain_rate_mean REAL, volume_ratio REAL, cg_iterations INTEGER,
  step_ok INTEGER, step_compute_us REAL, latency_us REAL, mtu_length_m REAL,
  mtu_velocity_m_s REAL);
-- rt/myofem/<limb>/joint: one row per step of a limb (rad, rad/s, N m), and one joint_muscle
-- row per muscle of it for that step (seq), in the limb's order (N, N m, m).
CREATE TABLE IF NOT EXISTS joint_state(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, sim_time_ns INTEGER NOT NULL,
  source_time_ns INTEGER NOT NULL, receive_ns INTEGER NOT NULL, joint TEXT NOT NULL,
  angle_rad REAL, angular_velocity_rad_s REAL, net_torque_n_m REAL, co_contraction REAL,
  step_ok INTEGER, at_limit INTEGER);
CREATE TABLE IF NOT EXISTS joint_muscle(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, muscle_index INTEGER NOT NULL,
  muscle TEXT NOT NULL, force_n REAL, force_x_n REAL, force_y_n REAL, force_z_n REAL,
  torque_n_m REAL, moment_arm_m REAL);
-- rt/myofem/<muscle>/mesh: positions float32 xyz (m), strain float32 per vertex.
CREATE TABLE IF NOT EXISTS surface_frame(
  topic_id INTEGER NOT NULL, mesh_version INTEGER NOT NULL, seq INTEGER NOT NULL,
  sim_time_ns INTEGER NOT NULL, receive_ns INTEGER NOT NULL, positions BLOB NOT NULL,
  strain BLOB NOT NULL);
-- rt/myofem/<muscle>/mesh_topology: rest_positions float32, triangles uint32, regions uint8.
CREATE TABLE IF NOT EXISTS surface_topology(
  topic_id INTEGER NOT NULL, mesh_version INTEGER NOT NULL, receive_ns INTEGER NOT NULL,
  rest_positions BLOB NOT NULL, triangles BLOB NOT NULL, triangle_region BLOB NOT NULL,
  region_names TEXT NOT NULL);
-- rt/myofem/<muscle>/status.
CREATE TABLE IF NOT EXISTS server_status(
  topic_id INTEGER NOT NULL, seq INTEGER NOT NULL, wall_time_ns INTEGER NOT NULL,
  receive_ns INTEGER NOT NULL, state TEXT NOT NULL, real_time_factor REAL, steps INTEGER,
  deadline_misses INTEGER, frames_accepted INTEGER, samples_accepted INTEGER,
  rejected_non_finite INTEGER, rejected_channel_count INTEGER, rejected_sample_rate INTEGER,
  rejected_too_large INTEGER, rejected_empty INTEGER, rejected_seq INTEGER,
  rejected_time INTEGER, rejected_queue_full INTEGER, gaps_filled INTEGER,
  samples_filled INTEGER, stream_restarts INTEGER, simulation_resets INTEGER,
  publish_errors INTEGER, step_compute_us_max REAL, mvc REAL, last_error TEXT,
  frames_lost INTEGER, rejected_out_of_range INTEGER, motion_frames_accepted INTEGER,
  motion_rejected INTEGER, motion_frames_lost INTEGER, motion_holds INTEGER,
  motion_stale INTEGER, preconditioner_refreshes INTEGER, late_refreshes INTEGER,
  refresh_waits INTEGER, deterministic INTEGER, motion_gaps_filled INTEGER);
-- rt/myofem/muscles.
CREATE TABLE IF NOT EXISTS muscle_info(
  topic_id INTEGER NOT NULL, receive_ns INTEGER NOT NULL, daemon TEXT, version TEXT,
  muscles TEXT);
-- Where a topic's sequence broke, as the recorder saw it: 'restart', a new publisher (its
-- seq went back, e.g. the daemon was restarted), or 'lost', samples never received (seq
-- jumped ahead; noted for EMG frames and states, whose QoS is reliable). receive_ns of the
-- last sample before the break and of the first after it.
CREATE TABLE IF NOT EXISTS gap(
  topic_id INTEGER NOT NULL, kind TEXT NOT NULL, seq_before INTEGER NOT NULL,
  seq_after INTEGER NOT NULL, receive_before_ns INTEGER NOT NULL,
  receive_after_ns INTEGER NOT NULL, lost INTEGER NOT NULL);
CREATE INDEX IF NOT EXISTS emg_frame_time ON emg_frame(topic_id, t0_ns);
CREATE INDEX IF NOT EXISTS motion_frame_time ON motion_frame(topic_id, t0_ns);
CREATE INDEX IF NOT EXISTS muscle_state_time ON muscle_state(topic_id, sim_time_ns);
CREATE INDEX IF NOT EXISTS joint_state_time ON joint_state(topic_id, sim_time_ns);
CREATE INDEX IF NOT EXISTS joint_muscle_seq ON joint_muscle(topic_id, seq);
CREATE INDEX IF NOT EXISTS surface_frame_time ON surface_frame(topic_id, sim_time_ns);
CREATE INDEX IF NOT EXISTS server_status_time ON server_status(topic_id, wall_time_ns);
)SQL";

}  // namespace myofem::clients
