// The voxel hash (registration/search/voxel_hash.hpp): every inserted key is found again, negative
// and UTM-scale keys included, and a second insertion returns the first index.

#include "registration/search/voxel_hash.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace georeg;
using namespace georeg::registration;

TEST(VoxelHash, FindsEveryInsertedKeyIncludingNegativeAndUtmScale) {
  VoxelHash hash(4);
  std::vector<VoxelKey> keys;
  for (int i = -300; i < 300; ++i) keys.push_back({i, -2 * i, 54000000 + i});
  for (std::size_t i = 0; i < keys.size(); ++i) {
    bool inserted = false;
    EXPECT_EQ(hash.insert(keys[i], inserted), i);
    EXPECT_TRUE(inserted);
  }
  bool inserted = true;
  EXPECT_EQ(hash.insert(keys[17], inserted), 17u);
  EXPECT_FALSE(inserted);
  for (std::size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(hash.find(keys[i]), i);
  EXPECT_EQ(hash.find({1, 1, 1}), VoxelHash::kNone);
}
