#include "myofemd/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace myofem::daemon {

std::string lock_memory() {
  if (mlockall(MCL_CURRENT) == 0) return {};
  return std::string("mlockall: ") + std::strerror(errno) +
         " (raise RLIMIT_MEMLOCK or grant CAP_IPC_LOCK)";
}

std::string make_realtime(std::thread& t, int priority) {
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(t.native_handle(), SCHED_FIFO, &p);
  if (rc == 0) return {};
  return std::string("SCHED_FIFO: ") + std::strerror(rc) +
         " (grant CAP_SYS_NICE or an rtprio limit)";
}

int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int64_t wall_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace myofem::daemon
