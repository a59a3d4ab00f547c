// Linear-axis tick labels: as many digits as the tick spacing needs, never two alike.

#include <gtest/gtest.h>
#include <vtkAxis.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "chart_figure.h"
#include "number_text.h"

using silodem::render::detail::niceTicks;
using silodem::render::detail::tickLabels;

namespace {

using Labels = std::vector<std::string>;

// Ticks as niceTicks places them: from the first multiple of `step` at or above `lo`, by adding.
std::vector<double> ticksFrom(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  return ticks;
}

Labels axisLabels(vtkAxis* axis) {
  Labels out;
  vtkStringArray* labels = axis->GetTickLabels();
  for (vtkIdType i = 0; labels && i < labels->GetNumberOfValues(); ++i) out.push_back(labels->GetValue(i));
  return out;
}

}  // namespace

TEST(TickLabels, HalfStepsKeepTheirDecimal) {
  EXPECT_EQ(tickLabels({2.0, 2.5, 3.0}, 0.5), (Labels{"2.0", "2.5", "3.0"}));
  EXPECT_EQ(tickLabels({0.0, 2.5, 5.0, 7.5, 10.0}, 2.5), (Labels{"0.0", "2.5", "5.0", "7.5", "10.0"}));
  EXPECT_EQ(tickLabels({0.0, 0.25, 0.5, 0.75, 1.0}, 0.25), (Labels{"0.00", "0.25", "0.50", "0.75", "1.00"}));
  EXPECT_EQ(tickLabels({-0.25, 0.0, 0.25}, 0.25), (Labels{"-0.25", "0.00", "0.25"}));
}

TEST(TickLabels, RoundStepsStayShort) {
  EXPECT_EQ(tickLabels({0.0, 2.0, 4.0, 6.0}, 2.0), (Labels{"0", "2", "4", "6"}));
  EXPECT_EQ(tickLabels({1000.0, 1500.0, 2000.0}, 500.0), (Labels{"1000", "1500", "2000"}));
  // Ticks reached by adding 0.1 carry rounding noise; it must not show.
  EXPECT_EQ(tickLabels(ticksFrom(0.0, 0.5, 0.1), 0.1), (Labels{"0.0", "0.1", "0.2", "0.3", "0.4", "0.5"}));
  // Nearly zero is zero, never "-0".
  EXPECT_EQ(tickLabels({-0.1, -1e-17, 0.1}, 0.1), (Labels{"-0.1", "0.0", "0.1"}));
}

TEST(TickLabels, LargeAndTinyValuesUseExponents) {
  EXPECT_EQ(tickLabels({100000.0, 125000.0, 150000.0}, 25000.0), (Labels{"1e+05", "1.25e+05", "1.5e+05"}));
  EXPECT_EQ(tickLabels({0.0, 2.5e-5, 5e-5}, 2.5e-5), (Labels{"0", "2.5e-05", "5e-05"}));
}

// Every round step of niceTicks at many magnitudes and offsets: each label reads back as its
// tick to a thousandth of the step, so no two ticks of an axis read the same.
TEST(TickLabels, EveryLabelReadsBackAndAllAreDistinct) {
  int axes = 0;
  for (int k = -7; k <= 7; ++k)
    for (double m : {1.0, 2.0, 2.5, 5.0})
      for (double offset : {0.0, -3.0, 7.0, 123.0, -4321.0}) {
        const double step = m * std::pow(10.0, k);
        const double lo = (offset - 0.37) * step, hi = lo + 7.3 * step;
        const std::vector<double> ticks = ticksFrom(lo, hi, step);
        const Labels labels = tickLabels(ticks, step);
        ASSERT_EQ(labels.size(), ticks.size());
        std::set<std::string> distinct(labels.begin(), labels.end());
        EXPECT_EQ(distinct.size(), labels.size()) << "step " << step << " from " << lo;
        for (std::size_t i = 0; i < ticks.size(); ++i) {
          EXPECT_NEAR(std::strtod(labels[i].c_str(), nullptr), ticks[i], 1e-3 * step)
              << labels[i] << " for " << ticks[i] << ", step " << step;
          EXPECT_FALSE(labels[i][0] == '-' && std::strtod(labels[i].c_str(), nullptr) == 0.0) << labels[i];
        }
        ++axes;
      }
  EXPECT_EQ(axes, 15 * 4 * 5);
}

// The axis itself: a short y axis over [0, 10] (or [0, 1]) gets ticks 2.5 (0.25) apart, and
// they are labelled so, not "2" ("0.2").
TEST(TickLabels, ShortLinearAxisLabelsQuarterSteps) {
  vtkNew<vtkAxis> axis;
  niceTicks(axis, 0.0, 10.0, 220.0, 20, false);
  EXPECT_EQ(axisLabels(axis), (Labels{"0.0", "2.5", "5.0", "7.5", "10.0"}));
  niceTicks(axis, 0.0, 1.0, 220.0, 20, false);
  EXPECT_EQ(axisLabels(axis), (Labels{"0.00", "0.25", "0.50", "0.75", "1.00"}));
}
