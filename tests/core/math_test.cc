// core/math.h: angle units and the order statistics the stages share.
#include "scan2bim/core/math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace scan2bim {
namespace {

TEST(Math, AnglesMatchTheExpressionsTheyReplace) {
  for (double deg : {0.0, 0.02, 10.0, 15.0, 45.0, 90.0, 137.5}) {
    EXPECT_EQ(Radians(deg), deg * M_PI / 180.0) << deg;  // bit-identical
    EXPECT_NEAR(Degrees(Radians(deg)), deg, 1e-12);
    EXPECT_NEAR(deg * kDeg, Radians(deg), 1e-15);
  }
  EXPECT_EQ(kDeg, M_PI / 180.0);
}

TEST(Math, MedianIsTheUpperMiddleValue) {
  EXPECT_FALSE(Median(std::vector<double>{}).has_value());
  EXPECT_EQ(*Median(std::vector<double>{3, 1, 2}), 2.0);
  EXPECT_EQ(*Median(std::vector<double>{4, 1, 3, 2}), 3.0);  // rank size/2, not 2.5
  EXPECT_EQ(*Median(std::vector<float>{5.f}), 5.f);
}

TEST(Math, NthSmallestAndQuantile) {
  std::vector<double> v = {9, 0, 8, 1, 7, 2, 6, 3, 5, 4};
  EXPECT_EQ(NthSmallest(&v, 0), 0.0);
  EXPECT_EQ(NthSmallest(&v, 9), 9.0);
  EXPECT_EQ(NthSmallest(&v, 3), 3.0);
  EXPECT_FALSE(Quantile(std::vector<double>{}, 0.5).has_value());
  EXPECT_EQ(*Quantile(v, 0.0), 0.0);
  EXPECT_EQ(*Quantile(v, 1.0), 9.0);
  EXPECT_EQ(*Quantile(v, 0.5), 4.0);  // rank floor(0.5 * 9)
  EXPECT_EQ(*Quantile(v, 2.0), 9.0);  // q clamped to [0, 1]
}

}  // namespace
}  // namespace scan2bim
