#pragma once
// Test helpers: a temporary folder that cleans up after itself, reading a file whole, and tiny
// synthetic data.

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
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

// How often `what` occurs in `text`.
inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The whole of a (small) text file, e.g. a report.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

#include <cmath>
#include <vector>

// A settled-looking packing in a cylinder: a jittered simple-cubic lattice of spheres of
// diameter 1 (d), radius `cylinder`, from z = 0.5 to `height`; particles below z = 2 are the
// fixed base. Deterministic for a given seed.
struct SyntheticPacking {
  std::vector<double> x, y, z, radius, zInitial;
  std::vector<int> immobile;
  std::size_t size() const { return x.size(); }
};

inline SyntheticPacking makePacking(double cylinder, double height, unsigned seed = 7) {
  SyntheticPacking p;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  for (double z = 0.5; z <= height; z += 1.0)
    for (double yy = -cylinder + 0.5; yy <= cylinder - 0.5; yy += 1.0)
      for (double xx = -cylinder + 0.5; xx <= cylinder - 0.5; xx += 1.0) {
        if (std::hypot(xx, yy) > cylinder - 0.5) continue;
        p.x.push_back(xx + jitter(rng));
        p.y.push_back(yy + jitter(rng));
        p.z.push_back(z + jitter(rng));
        p.radius.push_back(0.5);
        p.zInitial.push_back(p.z.back());
        p.immobile.push_back(z < 2.0 ? 1 : 0);
      }
  return p;
}
