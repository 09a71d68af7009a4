// The bonded kernel moves ball motion into its lanes and forces out of them with 8 x 8
// transposes; they must put every double exactly where the element-by-element copy does.
#include <gtest/gtest.h>

#include "core/engine/lane_transpose.h"

namespace rockcut {
namespace {

TEST(LaneTranspose, RecordsToLanesPutElementCOfRecordKAtColumnCRowK) {
  // Records of 10 doubles (a ball's motion), read from scattered places.
  double records[20][10];
  for (int k = 0; k < 20; ++k)
    for (int c = 0; c < 10; ++c) records[k][c] = 100.0 * k + c + 0.25;
  const int pick[8] = {7, 3, 19, 3, 0, 12, 5, 11};  // repeats allowed: a ball in two lanes
  const double* rows[8];
  for (int k = 0; k < 8; ++k) rows[k] = records[pick[k]];
  double columns[8][16] = {};
  double* out[8];
  for (int c = 0; c < 8; ++c) out[c] = &columns[c][4];  // at a lane offset, as the kernel does
  transpose8x8(rows, out);
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 8; ++k) EXPECT_EQ(columns[c][4 + k], records[pick[k]][c]) << c << "," << k;
  for (int c = 0; c < 8; ++c) {
    for (int k = 0; k < 4; ++k) EXPECT_EQ(columns[c][k], 0.0);
    for (int k = 12; k < 16; ++k) EXPECT_EQ(columns[c][k], 0.0);
  }
}

TEST(LaneTranspose, LanesToRecordsWriteTheFirstEightOfEachRecordAndNothingElse) {
  double columns[8][8];
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 8; ++k) columns[c][k] = -(10.0 * c + k) - 0.5;
  // Records of 9 doubles side by side (pair outputs): the ninth of each is left alone.
  double records[8 * 9 + 1];
  for (double& r : records) r = 7.0;
  const double* in[8];
  double* rows[8];
  for (int c = 0; c < 8; ++c) in[c] = columns[c];
  for (int k = 0; k < 8; ++k) rows[k] = &records[9 * k];
  transpose8x8(in, rows);
  for (int k = 0; k < 8; ++k) {
    for (int c = 0; c < 8; ++c) EXPECT_EQ(records[9 * k + c], columns[c][k]) << k << "," << c;
    EXPECT_EQ(records[9 * k + 8], 7.0) << k;
  }
  EXPECT_EQ(records[72], 7.0);
}

}  // namespace
}  // namespace rockcut
