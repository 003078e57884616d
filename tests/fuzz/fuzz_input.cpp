#include "fuzz/fuzz_input.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace myofem::fuzz {

std::string fuzz_path(const std::string& tag, const std::string& extension) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/myofem_fuzz_" + std::to_string(getpid()) +
         "_" + tag + extension;
}

FuzzFile::FuzzFile(std::string_view bytes, const std::string& tag, const std::string& extension)
    : path_(fuzz_path(tag, extension)) {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path_.c_str());
    std::abort();
  }
}

FuzzFile::~FuzzFile() { std::remove(path_.c_str()); }

}  // namespace myofem::fuzz
