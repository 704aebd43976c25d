#include <gtest/gtest.h>
#include "accel/sphere_paths.h"
TEST(SpherePaths, Smoke) { std::vector<lmm::RefractedPath> out; lmm::sphere_refracted_paths({10,0,0},{0,0,0},1,1.5,{-3,0.2,0},out); EXPECT_EQ(out.size(),1u); }
