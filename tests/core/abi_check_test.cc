#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/abi_check.h"

namespace eyecatch {
namespace {

TEST(AbiCheck, TheSameLayoutPasses) { EXPECT_NO_THROW(CheckAbi()); }

// The layout of a program compiled for AVX-512 without the library's definitions (the case).
TEST(AbiCheck, AnotherAlignmentIsReportedWithTheFix) {
  try {
    CheckAbi(320, 64, 64, 64);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("sizeof(BallMeasurement) 320"));
    // The library's own layout: this test is compiled with its definitions (TheSameLayoutPasses).
    EXPECT_THAT(e.what(), testing::HasSubstr("sizeof(BallMeasurement) " + std::to_string(sizeof(BallMeasurement))));
    EXPECT_THAT(e.what(), testing::HasSubstr("find_package(eyecatch)"));
  }
}

}  // namespace
}  // namespace eyecatch
