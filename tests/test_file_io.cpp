// core/file_io: the small path helpers that name results after their folders.
#include <gtest/gtest.h>

#include "core/file_io.hpp"

namespace ffr {
namespace {

TEST(FolderName, IsTheLastNameWithOrWithoutATrailingSeparator) {
  EXPECT_EQ(folder_name("runs/demo"), "demo");
  EXPECT_EQ(folder_name("runs/demo/"), "demo");  // was "", an empty label in the viewer
  EXPECT_EQ(folder_name("data/policies/appo-r2t"), "appo-r2t");
  EXPECT_EQ(folder_name("demo"), "demo");
}

}  // namespace
}  // namespace ffr
