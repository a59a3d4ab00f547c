#include "free_cores.h"

#include <unistd.h>

#include <cstdio>

namespace silodem {

int freeCoresNow() {
  // The fourth field of /proc/loadavg is "runnable/all": the threads runnable now, on every
  // core of the machine, the reader included. A single sample, so a process that runs now and
  // then may be missed or counted; the chooser asks again before every trial.
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return -1;
  double load1, load5, load15;
  int runnable = 0, threads = 0;
  const int got = std::fscanf(f, "%lf %lf %lf %d/%d", &load1, &load5, &load15, &runnable, &threads);
  std::fclose(f);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (got != 5 || runnable < 1 || cores < 1) return -1;
  return cores > runnable ? static_cast<int>(cores - runnable) : 0;
}

}  // namespace silodem
