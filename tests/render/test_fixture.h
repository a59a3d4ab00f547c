#pragma once
// Test helpers: a temporary folder that cleans up after itself, and tiny synthetic data.

#include <filesystem>
#include <random>
#include <string>
#include <system_error>

// A fresh folder under the system temp dir, removed at the end of the test unless
// SILODEM_KEEP_TEST_PNGS is set (to look at the figures).
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("silodem-render-" + name + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (std::getenv("SILODEM_KEEP_TEST_PNGS")) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};
