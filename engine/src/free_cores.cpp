#include "free_cores.h"

#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace silodem {

namespace {

// Threads of this process that are runnable now ("R" in /proc/self/task/*/stat): the caller,
// and any OpenMP worker still spinning after a parallel region; -1 if unreadable.
int ownRunnableThreads() {
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return -1;
  int runnable = 0;
  while (const dirent* d = readdir(dir)) {
    if (d->d_name[0] < '0' || d->d_name[0] > '9') continue;
    const std::string path = std::string("/proc/self/task/") + d->d_name + "/stat";
    std::FILE* f = std::fopen(path.c_str(), "r");
    if (!f) continue;  // the thread ended meanwhile
    char buf[512];
    const size_t got = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    buf[got] = 0;
    // "tid (name) S ...": the state follows the last ')' (a name may hold parentheses).
    const char* close = std::strrchr(buf, ')');
    if (close && close[1] == ' ' && close[2] == 'R') ++runnable;
  }
  closedir(dir);
  return runnable;
}

}  // namespace

int freeCoresNow() {
  // The fourth field of /proc/loadavg is "runnable/all": the threads runnable now on every
  // core of the machine, the reader's own included. A single sample, so a process that runs
  // now and then may be missed or counted; the chooser asks again before every trial. The
  // load averages are skipped as words, so the locale's decimal point does not matter.
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return -1;
  int runnable = 0, threads = 0;
  const int got = std::fscanf(f, "%*s %*s %*s %d/%d", &runnable, &threads);
  std::fclose(f);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const int own = ownRunnableThreads();
  if (got != 2 || runnable < 1 || cores < 1 || own < 1) return -1;
  const long others = runnable > own ? runnable - own : 0;
  const long free = cores - others - 1;
  return free > 0 ? static_cast<int>(free) : 0;
}

}  // namespace silodem
