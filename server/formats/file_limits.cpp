#include "formats/file_limits.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace myofem::io {

std::uintmax_t checked_file_size(const std::string& path, std::uintmax_t cap, const char* kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw std::runtime_error(path + ": cannot open for reading");
  if (!fs::is_regular_file(st)) throw std::runtime_error(path + ": not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot open for reading");
  if (bytes > cap) {
    throw std::runtime_error(path + ": " + std::to_string(bytes) + " bytes: larger than any " +
                             kind + " (at most " + std::to_string(cap) + ")");
  }
  return bytes;
}

void check_count_fits(long long count, const char* what, std::uintmax_t file_bytes,
                      int min_entry_bytes, const std::string& where) {
  const std::uintmax_t most = file_bytes / static_cast<std::uintmax_t>(min_entry_bytes);
  if (count >= 0 && static_cast<std::uintmax_t>(count) <= most) return;
  if (count < 0)
    throw std::runtime_error(where + ": " + what + " " + std::to_string(count) + " is negative");
  throw std::runtime_error(where + ": " + what + " " + std::to_string(count) +
                           " cannot be: the file's " + std::to_string(file_bytes) +
                           " bytes hold at most " + std::to_string(most) + " (each takes " +
                           std::to_string(min_entry_bytes) + " bytes or more)");
}

}  // namespace myofem::io
