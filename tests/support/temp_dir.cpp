#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

namespace myofem::test {

std::filesystem::path test_temp_dir(const std::string& prefix) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace myofem::test
