#include "number_text.h"

#include <cmath>
#include <cstdio>

namespace silodem::render::detail {

std::string fmt(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

}  // namespace silodem::render::detail
