#include "output_checks.h"

#include <ctime>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "silodem/studies/strict_json.h"
#include <unistd.h>

#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/folder_lock.h"

namespace silodem::app {

namespace fs = std::filesystem;

namespace {

// The nearest folder that exists at or above p (made absolute), or "" with `why` set when a
// path component cannot be looked at (a name too long, a file in the middle of the path).
fs::path nearestFolder(const fs::path& p, std::string& why) {
  std::error_code ec;
  fs::path at = fs::absolute(p, ec);
  if (ec) {
    why = ec.message();
    return {};
  }
  while (true) {
    const fs::file_status st = fs::status(at, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
      why = at.string() + ": " + ec.message();
      return {};
    }
    if (fs::exists(st)) {
      if (fs::is_directory(st)) return at;
      why = at.string() + " exists and is not a folder";
      return {};
    }
    if (!at.has_relative_path()) break;
    at = at.parent_path();
  }
  why = "no existing folder above it";
  return {};
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", std::localtime(&t));
  return b;
}

}  // namespace

// A fresh folder for a run, never one that holds an earlier result.
std::string freshOutDir(const std::string& study) {
  const std::string base = "silodem-out/" + study + "-" + timestamp();
  std::string dir = base;
  for (int k = 2; fs::exists(dir); ++k) dir = base + "-" + std::to_string(k);
  return dir;
}

std::string probeWritable(const std::string& dir) {
  std::string tmpl = (fs::path(dir) / ".silodem-probe-XXXXXX").string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) return "cannot create a file in " + dir + ": " + std::strerror(errno);
  ::close(fd);
  ::unlink(tmpl.c_str());
  return "";
}

void checkRunOutput(const std::string& dir) {
  const std::string allowed = "a folder that can be created and written";
  if (dir.empty()) throw studies::ConfigError("--out", "\"\"", "a non-empty folder path");
  std::string why;
  const fs::path near = nearestFolder(dir, why);
  if (near.empty()) throw studies::ConfigError("--out", studies::jsonText(dir), allowed, why);
  if (const std::string e = probeWritable(near.string()); !e.empty())
    throw studies::ConfigError("--out", studies::jsonText(dir), allowed, e);
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    // Another process first: its folder holds a checkpoint that is not there to be resumed.
    if (studies::FolderLock::heldElsewhere(dir))
      throw studies::ConfigError("--out", studies::jsonText(dir), "a folder no other silodem process is using",
                                 "another silodem process is running in it; wait for it or stop it first");
    if (fs::exists(fs::path(dir) / "result.json", ec))
      throw studies::ConfigError("--out", studies::jsonText(dir), "a folder without an earlier result.json",
                                 "it already holds a result; use `silodem resume` or another folder");
    if (fs::exists(fs::path(dir) / studies::kCheckpointFileName, ec))
      throw studies::ConfigError("--out", studies::jsonText(dir), "a folder without an interrupted run",
                                 std::string("it holds ") + studies::kCheckpointFileName +
                                     "; continue it with `silodem resume " + dir + "` or use another folder");
  }
  // The packing cache is written first of all (the pour), beside the run folder.
  const fs::path cache = fs::absolute(dir, ec).parent_path() / "packings";
  const fs::path cacheNear = nearestFolder(cache, why);
  if (cacheNear.empty())
    throw studies::ConfigError("--out", studies::jsonText(dir), "a folder whose parent can hold the packing cache " + cache.string(),
                               why);
  if (const std::string e = probeWritable(cacheNear.string()); !e.empty())
    throw studies::ConfigError("--out", studies::jsonText(dir), "a folder whose parent can hold the packing cache " + cache.string(), e);
}

void checkOutputFile(const std::string& field, const std::string& path) {
  const std::string allowed = "a file path in a folder that can be written";
  if (path.empty()) throw studies::ConfigError(field, "\"\"", allowed);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw studies::ConfigError(field, studies::jsonText(path), allowed, ec.message());
  if (fs::is_directory(st)) throw studies::ConfigError(field, studies::jsonText(path), allowed, "it is a folder");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  const fs::file_status pst = fs::status(parent, ec);
  if (!fs::is_directory(pst))
    throw studies::ConfigError(field, studies::jsonText(path), allowed, "its folder " + parent.string() + " does not exist");
  if (const std::string e = probeWritable(parent.string()); !e.empty())
    throw studies::ConfigError(field, studies::jsonText(path), allowed, e);
}

}  // namespace silodem::app
