#pragma once
// Prescribed motion of the cylindrical side wall along z: piecewise-constant velocity.
// The base never moves (docs/physics.md, "Container").
#include <vector>

namespace silodem {

struct WallSegment {
  double duration;  // tau; the wall moves at `velocity` for this long
  double velocity;  // d/tau along +z (negative: downward)
};

class WallProgram {
 public:
  WallProgram() = default;
  explicit WallProgram(std::vector<WallSegment> segments) : segments_(std::move(segments)) {}

  // Velocity at time t measured from the program start; zero before and after.
  double velocity(double t) const {
    if (t < 0) return 0;
    double t0 = 0;
    for (const WallSegment& s : segments_) {
      if (t < t0 + s.duration) return s.velocity;
      t0 += s.duration;
    }
    return 0;
  }
  // Wall displacement since the program start: exact integral of velocity().
  double displacement(double t) const {
    double dz = 0, t0 = 0;
    for (const WallSegment& s : segments_) {
      if (t <= t0) break;
      double span = (t < t0 + s.duration ? t - t0 : s.duration);
      dz += s.velocity * span;
      t0 += s.duration;
    }
    return dz;
  }
  double totalDuration() const {
    double t = 0;
    for (const WallSegment& s : segments_) t += s.duration;
    return t;
  }
  const std::vector<WallSegment>& segments() const { return segments_; }

 private:
  std::vector<WallSegment> segments_;
};

}  // namespace silodem
