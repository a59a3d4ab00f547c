#pragma once

namespace silodem::app {
// The commit this binary was built from (short hash, "-dirty" with uncommitted changes,
// "unknown" outside git), written at build time by cmake/git_commit.cmake.
extern const char* const kGitCommit;
}  // namespace silodem::app
