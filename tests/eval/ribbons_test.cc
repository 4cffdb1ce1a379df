// A model window of k parts matching k truth windows in a row (IfcOpenHouse:
// three IfcWindows sharing their 9 cm jamb bars, found as one 5.05 m window of
// 3 parts), and only then.
#include <gtest/gtest.h>

#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {
namespace {

Opening Window(const std::string& id, double x, double w, int parts = 1) {
  Opening o;
  o.id = id;
  o.center = {x, 0.18, 1.2};
  o.width = w;
  o.height = 1.6;
  o.axis = {1, 0};
  o.parts = parts;
  return o;
}

// IfcOpenHouse's south wall: the ribbon (1.86 m windows 1.77 m apart) and a
// fourth window 2.5 m further.
std::vector<Opening> Truth() {
  return {Window("w0", -3.97, 1.86), Window("w1", -2.2, 1.86), Window("w2", -0.43, 1.86),
          Window("w3", 3.0, 1.86)};
}

TEST(eval_ribbons, ThreePartsMatchTheThreeWindows) {
  const std::vector<Opening> pred = {Window("p", -2.2, 5.05, 3), Window("q", 3.02, 1.84)};
  const OpeningScores s = MatchOpenings(Truth(), pred, 0.3, 0.5, 0.15);
  EXPECT_EQ(s.tp, 4);
  EXPECT_EQ(s.fp, 0);
  EXPECT_DOUBLE_EQ(*s.precision, 1.0);  // two predictions, both right
  EXPECT_DOUBLE_EQ(*s.recall, 1.0);
  ASSERT_EQ(s.matches.size(), 4u);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(s.matches[t].truth, t);
    EXPECT_EQ(s.matches[t].pred, 0);
    EXPECT_EQ(s.matches[t].ribbon, 3);
    EXPECT_NEAR(s.matches[t].iou, 5.05 / 5.40, 1e-9);  // union -4.90..0.50
    EXPECT_NEAR(s.matches[t].width_error_m, 5.05 - 5.40, 1e-9);
  }
  EXPECT_EQ(s.matches[3].ribbon, 1);
}

TEST(eval_ribbons, OnlyWithAsManyPartsAsWindows) {
  // One-to-one (no ribbon gap): the 5.05 m window matches the middle one only.
  OpeningScores s = MatchOpenings(Truth(), {Window("p", -2.2, 5.05, 3)}, 0.3, 0.5);
  EXPECT_EQ(s.tp, 1);
  EXPECT_EQ(s.matches[0].truth, 1);
  // Two parts: no pair of the three is centred on it; one part: never a ribbon.
  for (int parts : {1, 2}) {
    s = MatchOpenings(Truth(), {Window("p", -2.2, 5.05, parts)}, 0.3, 0.5, 0.15);
    EXPECT_EQ(s.tp, 1) << parts;
    EXPECT_EQ(s.matches[0].ribbon, 1) << parts;
  }
  // Four parts: the fourth window is no neighbour (2.5 m of wall between).
  s = MatchOpenings(Truth(), {Window("p", -0.5, 7.8, 4)}, 0.3, 0.5, 0.15);
  EXPECT_EQ(s.tp, 0);
  // Windows 30 cm apart are no ribbon, whatever the part count.
  std::vector<Opening> apart = {Window("a", -2.3, 1.86), Window("b", -0.14, 1.86),
                                Window("c", 2.02, 1.86)};
  s = MatchOpenings(apart, {Window("p", -0.14, 6.2, 3)}, 0.3, 0.5, 0.15);
  EXPECT_EQ(s.tp, 1);
}

}  // namespace
}  // namespace scan2bim::eval
