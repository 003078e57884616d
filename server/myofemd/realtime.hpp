#pragma once
// Real-time scheduling and memory locking, when the system permits them.

#include <string>
#include <thread>

namespace myofem::daemon {

/// Locks the process's current pages in memory (no page faults in the step loop, whose memory
/// is all allocated before this is called).
/// Returns an empty string, or why it could not (the caller warns).
std::string lock_memory();

/// Gives `t` SCHED_FIFO at `priority` (1..99). Returns an empty string, or why it could not.
std::string make_realtime(std::thread& t, int priority);

/// Monotonic clock (ns), from the vDSO: no system call, usable in the step loop.
int64_t monotonic_ns();
/// Wall clock (ns since the Unix epoch).
int64_t wall_ns();

}  // namespace myofem::daemon
