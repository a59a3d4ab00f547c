#pragma once
// The width of the second skin (near_list.h), chosen again at each near build. A narrow skin
// leaves fewer untouching pairs for every step to walk, but the near entries must then be
// built more often, since a build is due once a grain has moved half the skin. No result
// depends on the width, only the speed: a pair left out cannot touch before the next build,
// whatever the width (near_list.h).
//
// The choice is made from counts, not timings, so it is the same on every run and thread
// count. The cost of a step, in units of one near entry's pair forces:
//   near entries within the skin  +  kBuildPerListEntry * list entries / steps between builds,
// where the steps between builds are taken to grow with the skin: the fastest grain is taken
// to go on as it went since the last build. Each build counts the list entries within half,
// one and two times the skin; the next build moves to the cheapest of the three.
#include <cmath>
#include <cstdint>
#include <limits>

namespace silodem {

class NearSkinChooser {
 public:
  // What a near build costs per list entry, against the pair forces of one near entry that
  // does not touch (those are the entries a narrower skin leaves out): 0.65 at 20,000 grains,
  // where such an entry costs a mispredicted branch, to 1.3 at 3,000, where the processor
  // predicts it (`silodem bench`, AMD EPYC, one thread, second skins of 0.02 and 0.005 d).
  static constexpr double kBuildPerListEntry = 1.0;

  // Entries a build counts: within half the skin, the skin and twice the skin.
  struct Counts {
    int64_t half = 0, same = 0, twice = 0;
    int64_t listEntries = 0;
    Counts& operator+=(const Counts& o) {
      half += o.half;
      same += o.same;
      twice += o.twice;
      listEntries += o.listEntries;
      return *this;
    }
  };

  // The narrowest skin tried is the widest over this: the near entries are then the touching
  // pairs and hardly more.
  static constexpr double kNarrowing = 16;

  // Starts at the widest skin; every later skin is the widest halved or doubled, within the
  // bounds.
  void reset(double narrowest, double widest) {
    lo_ = narrowest;
    hi_ = widest;
    skin_ = widest;
  }
  double skin() const { return skin_; }

  // At a near build, before it: what the last build counted (at the skin in force now), the
  // largest squared move of a grain since that build and the steps since. Returns the skin
  // for this build.
  double choose(const Counts& last, double maxMove2, int64_t steps) {
    if (last.listEntries <= 0 || steps <= 0 || !(maxMove2 >= 0)) return skin_;
    // The fastest grain's move a step; a build comes when it has gone half the skin.
    const double perStep = std::sqrt(maxMove2) / static_cast<double>(steps);
    auto cost = [&](int64_t near, double skin) {
      const double between = perStep > 0 ? 0.5 * skin / perStep : std::numeric_limits<double>::infinity();
      return static_cast<double>(near) + kBuildPerListEntry * static_cast<double>(last.listEntries) / between;
    };
    // Strictly cheaper, or the width stays: two widths alike in cost may alternate, at no loss.
    double best = cost(last.same, skin_), pick = skin_;
    if (0.5 * skin_ >= lo_ * (1 - 1e-12)) {
      const double c = cost(last.half, 0.5 * skin_);
      if (c < best) best = c, pick = 0.5 * skin_;
    }
    if (2 * skin_ <= hi_ * (1 + 1e-12)) {
      const double c = cost(last.twice, 2 * skin_);
      if (c < best) best = c, pick = 2 * skin_;
    }
    skin_ = pick;
    return skin_;
  }

 private:
  double lo_ = 0, hi_ = 0, skin_ = 0;
};

}  // namespace silodem
