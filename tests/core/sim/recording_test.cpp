#include "passivearm/sim/recording.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passivearm {
namespace {

Recording Filled(int samples) {
  Recording rec;
  rec.AddSeries("/user/signal", "1");
  rec.Allocate(samples, 2, 1);
  for (int k = 0; k < samples; ++k) {
    rec.time[k] = 0.1 * k;
    rec.state_q.row(k) << k, -k;
    rec.ref_coordinate(k, 0) = 1;
    rec.control_status[k] = k % 2;
    rec.series[0].values(k, 0) = 2.0 * k;
  }
  return rec;
}

TEST(Recording, AllocateFillsEveryFieldWithNaN) {
  Recording rec;
  rec.AddSeries("/user/signal", "1", {"a", "b"});
  rec.Allocate(3, 2, 1);
  EXPECT_EQ(rec.time.size(), 3);
  EXPECT_EQ(rec.state_qd.rows(), 3);
  EXPECT_EQ(rec.state_qd.cols(), 2);
  EXPECT_EQ(rec.ref_pdd.cols(), 1);
  EXPECT_TRUE(rec.state_qd.array().isNaN().all());
  EXPECT_TRUE(rec.lock_loss.array().isNaN().all());
  EXPECT_EQ(rec.ref_coordinate(2, 0), -1);
  EXPECT_EQ(rec.brake.sum(), 0);
  EXPECT_EQ(rec.series[0].values.rows(), 3);
  EXPECT_EQ(rec.series[0].values.cols(), 2);
  EXPECT_TRUE(rec.series[0].values.array().isNaN().all());
}

TEST(Recording, TruncateKeepsTheFirstSamples) {
  Recording rec = Filled(5);
  rec.Truncate(3);
  EXPECT_EQ(rec.size, 3);
  ASSERT_EQ(rec.time.size(), 3);
  ASSERT_EQ(rec.state_q.rows(), 3);
  ASSERT_EQ(rec.series[0].values.rows(), 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rec.time[k], 0.1 * k);
    EXPECT_EQ(rec.state_q(k, 1), -k);
    EXPECT_EQ(rec.control_status[k], k % 2);
    EXPECT_EQ(rec.series[0].values(k, 0), 2.0 * k);
  }
  EXPECT_EQ(rec.kinetic_energy.size(), 3);
  EXPECT_EQ(rec.brake.rows(), 3);
}

// A whole run keeps its arrays where they are: a sweep worker's reused recording is not copied
// at the end of every run.
TEST(Recording, TruncatingAWholeRunNeitherCopiesNorChangesIt) {
  Recording rec = Filled(4);
  const double* q = rec.state_q.data();
  const double* t = rec.time.data();
  rec.Truncate(4);
  EXPECT_EQ(rec.size, 4);
  EXPECT_EQ(rec.state_q.data(), q);
  EXPECT_EQ(rec.time.data(), t);
  EXPECT_EQ(rec.state_q(3, 0), 3.0);
  EXPECT_EQ(rec.series[0].values(3, 0), 6.0);
}

}  // namespace
}  // namespace passivearm
