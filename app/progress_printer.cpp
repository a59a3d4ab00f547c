#include "progress_printer.h"

#include <cstdio>

#include <unistd.h>

namespace silodem::app {

ProgressPrinter::ProgressPrinter(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

void ProgressPrinter::operator()(const studies::Progress& p) {
  if (quiet_) return;
  char eta[32] = "?";
  if (p.etaSeconds >= 0) std::snprintf(eta, sizeof eta, "%.0f s", p.etaSeconds);
  // A settle or relax ends on its kinetic energy, mostly well before its time bound (the %):
  // the energy says how far it is.
  char energy[40] = "";
  if (p.kineticEnergy >= 0) std::snprintf(energy, sizeof energy, "  E_k %.2g mgd", p.kineticEnergy);
  std::fprintf(stderr, "%s%-22s t = %8.2f tau  wall dz = %+7.3f d  %5.1f %%  %.3g particle-steps/s  ETA %s%s%s",
               tty_ ? "\r" : "", p.phase.c_str(), p.simTime, p.wallDistance, 100 * p.fraction, p.rate, eta,
               energy, tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
  open_ = tty_;
}

void ProgressPrinter::finishLine() {
  if (open_) std::fputc('\n', stderr);
  open_ = false;
}

}  // namespace silodem::app
