#pragma once
// `myofemd run` as the benchmarks that drive it from outside start and watch it.

#include <sys/types.h>

#include <string>

namespace myofem::bench {

/// Forks `myofemd run --config CONFIG` (the binary at `myofemd`), its stdout and stderr into
/// `log`. Returns the child's pid.
pid_t start_myofemd(const std::string& myofemd, const std::string& config, const std::string& log);

/// A memory figure of `pid` from /proc/PID/status, in MB: "VmRSS" (now) or "VmHWM" (peak).
/// NaN when the process or the field is gone.
double proc_memory_mb(pid_t pid, const std::string& field);

}  // namespace myofem::bench
