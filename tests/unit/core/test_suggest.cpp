#include <gtest/gtest.h>

#include "wflab/core/suggest.hpp"

using wflab::closest_match;
using wflab::did_you_mean;
using wflab::edit_distance;

TEST(Suggest, EditDistanceCountsAdjacentSwapsAsOneEdit) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("nx", ""), 2u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("lenght_x_m", "length_x_m"), 1u);
  EXPECT_EQ(edit_distance("nx", "ny"), 1u);
}

TEST(Suggest, ClosestMatchTakesTheSmallestDistance) {
  const std::vector<std::string> keys{"length_x_m", "length_y_m", "nx", "ny"};
  EXPECT_EQ(closest_match("nxx", keys), "nx");
  EXPECT_EQ(closest_match("lenght_y_m", keys), "length_y_m");
  EXPECT_EQ(closest_match("NX", keys), "nx");  // case-insensitive
}

TEST(Suggest, AMissingUnitSuffixIsAMatch) {
  EXPECT_EQ(closest_match("density", {"density_kg_m3"}), "density_kg_m3");
  EXPECT_EQ(closest_match("u", {"u_ms", "v_ms", "p_init_pa"}), "u_ms");
}

TEST(Suggest, NothingCloseGivesNoSuggestion) {
  EXPECT_EQ(closest_match("humidity", {"density_kg_m3"}), "");
  EXPECT_EQ(did_you_mean("superlu", {"klu", "eigen_lu", "gmres"}), "");
  EXPECT_EQ(did_you_mean("gmress", {"klu", "eigen_lu", "gmres"}), "did you mean 'gmres'?");
  EXPECT_EQ(closest_match("", {"a"}), "");
}
