#include "bench/daemon_process.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

namespace myofem::bench {

pid_t start_myofemd(const std::string& myofemd, const std::string& config, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(myofemd.c_str(), myofemd.c_str(), "run", "--config", config.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

double proc_memory_mb(pid_t pid, const std::string& field) {
  constexpr double kKibPerMib = 1024.0;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  const std::string key = field + ":";
  for (std::string line; std::getline(status, line);)
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size())) / kKibPerMib;
  return NAN;
}

}  // namespace myofem::bench
