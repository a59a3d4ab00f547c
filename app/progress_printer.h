#pragma once
// Progress on stderr: one line rewritten in place on a terminal, plain periodic lines otherwise.
#include "silodem/studies/run_control.h"

namespace silodem::app {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet);
  void operator()(const studies::Progress& p);
  void finishLine();  // ends an in-place line before other output

 private:
  bool quiet_, tty_;
  bool open_ = false;
};

}  // namespace silodem::app
