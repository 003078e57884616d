#pragma once
// What the fuzz targets share: the fuzzer's bytes as a file for readers that take a path, and
// typed fields taken off the front of the bytes for targets that drive a structure.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace myofem::fuzz {

/// The bytes written to a file of this process under $TMPDIR (or /tmp), named
/// myofem_fuzz_<pid>_<tag><extension>; removed when this goes.
class FuzzFile {
 public:
  FuzzFile(std::string_view bytes, const std::string& tag, const std::string& extension);
  ~FuzzFile();
  FuzzFile(const FuzzFile&) = delete;
  FuzzFile& operator=(const FuzzFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// The path FuzzFile would give `tag` and `extension` without writing it (a base name for
/// readers that add extensions themselves, as TetGen's does).
std::string fuzz_path(const std::string& tag, const std::string& extension);

/// Fields taken off the front of the input: each take() consumes sizeof(T) bytes, or gives 0
/// once the input runs out.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T take() {
    T v{};
    if (size_ - at_ >= sizeof v) {
      std::memcpy(&v, data_ + at_, sizeof v);
      at_ += sizeof v;
    } else {
      at_ = size_;
    }
    return v;
  }
  /// Up to `n` bytes as a string.
  std::string text(size_t n) {
    const size_t k = n < size_ - at_ ? n : size_ - at_;
    std::string s(reinterpret_cast<const char*>(data_ + at_), k);
    at_ += k;
    return s;
  }
  bool empty() const { return at_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

/// Runs `read` (a reader of the file at `path`): returning is fine, and so is the refusal a
/// reader promises for bad input, a std::runtime_error or std::invalid_argument whose message
/// names the file. A refusal that does not name it, or any other exception, aborts: a finding.
template <typename Read>
void expect_clean_refusal(const std::string& path, Read&& read) {
  const auto check = [&](const std::exception& e) {
    if (std::string_view(e.what()).find(path) != std::string_view::npos) return;
    std::fprintf(stderr, "fuzz: refusal does not name the file %s: %s\n", path.c_str(), e.what());
    std::abort();
  };
  try {
    read();
  } catch (const std::runtime_error& e) {
    check(e);
  } catch (const std::invalid_argument& e) {
    check(e);
  }
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace myofem::fuzz

/// Each target's entry point, as libFuzzer calls it (and replay_main.cpp does without it).
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
