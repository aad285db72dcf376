#include "gammarl/core/space.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace gammarl {
namespace {

TEST(Space, DiscreteContainsExactlyItsIndices) {
  const Space space = Space::discrete(36);
  EXPECT_TRUE(space.is_discrete());
  EXPECT_EQ(space.n(), 36);
  EXPECT_TRUE(space.contains(int64_t{0}));
  EXPECT_TRUE(space.contains(int64_t{35}));
  EXPECT_FALSE(space.contains(int64_t{36}));
  EXPECT_FALSE(space.contains(int64_t{-1}));
  EXPECT_EQ(space.to_string(), "Discrete(36)");
}

TEST(Space, BoxChecksSizeBoundsAndNan) {
  const Space space = Space::box({2, 3}, 0.0f, 1.0f);
  EXPECT_EQ(space.size(), 6);
  std::vector<float> inside(6, 0.5f);
  EXPECT_TRUE(space.contains(inside));
  inside[5] = 1.5f;
  EXPECT_FALSE(space.contains(inside));
  inside[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(space.contains(inside));
  EXPECT_FALSE(space.contains(std::vector<float>(5, 0.5f)));
  EXPECT_EQ(space.to_string(), "Box([2, 3], 0, 1)");
}

TEST(Space, BoxWithPerElementBounds) {
  const Space space = Space::box({2}, {-1.0f, -8.0f}, {1.0f, 8.0f});
  EXPECT_TRUE(space.contains(std::vector<float>{-1.0f, 7.0f}));
  EXPECT_FALSE(space.contains(std::vector<float>{-1.0f, 9.0f}));
  EXPECT_EQ(space.to_string(), "Box([2], low=[-1, -8], high=[1, 8])");
}

TEST(Space, RejectsMalformedDefinitions) {
  EXPECT_THROW(Space::discrete(0), std::invalid_argument);
  EXPECT_THROW(Space::box({2, 0}, 0.0f, 1.0f), std::invalid_argument);
  EXPECT_THROW(Space::box({2}, {1.0f, 0.0f}, {0.0f, 1.0f}), std::invalid_argument);
  EXPECT_THROW(Space::box({3}, std::vector<float>{0.0f}, std::vector<float>{1.0f}),
               std::invalid_argument);
}

}  // namespace
}  // namespace gammarl
