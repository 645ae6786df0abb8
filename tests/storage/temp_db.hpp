#pragma once
// A fresh database path per test, removed (with its WAL and shared-memory files) before and after.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace situate::testing {

class TempDb {
 public:
  explicit TempDb(const std::string& name)
      : path_(::testing::TempDir() + "situate_storage_" + std::to_string(::getpid()) + "_" + name +
              ".db") {
    remove();
  }
  ~TempDb() { remove(); }
  TempDb(const TempDb&) = delete;
  TempDb& operator=(const TempDb&) = delete;
  const std::string& path() const { return path_; }

 private:
  void remove() {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(path_ + suffix, ec);
  }
  std::string path_;
};

}  // namespace situate::testing
