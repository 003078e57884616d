#pragma once
// A fresh folder per test for the files it writes.

#include <filesystem>
#include <string>

namespace myofem::test {

/// temp_directory_path()/`prefix`_<current test's name>, created if missing.
std::filesystem::path test_temp_dir(const std::string& prefix);

}  // namespace myofem::test
