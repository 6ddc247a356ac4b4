#pragma once
// The tests' scratch files: a private temporary folder per test process, removed at its exit, so
// that two test programs (or two runs) never share a file name.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include <fmt/format.h>

namespace meridian::test {

inline std::string tmp(const std::string& name) {
  struct Dir {
    std::filesystem::path path = std::filesystem::temp_directory_path() / fmt::format("meridian_test.{}", ::getpid());
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static Dir dir;
  return (dir.path / name).string();
}

}  // namespace meridian::test
