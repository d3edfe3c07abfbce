#include <gtest/gtest.h>
#include "h2vtol/engine/audit.hpp"
#include "h2vtol/engine/report.hpp"
TEST(Smoke, SeedConverges) {
  auto d = h2vtol::size_study(h2vtol::seed_example_study());
  EXPECT_EQ(d.result.status, h2vtol::SizingStatus::converged);
}
