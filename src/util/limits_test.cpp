#include "util/limits.h"

#include <gtest/gtest.h>

namespace smear {
namespace {

TEST(Limits, MessageNamesTheRequestTheLimitAndTheFlag) {
    EXPECT_EQ(LimitMessage("the resolution 10000 x 10000", 100000000, 33554432, "pixels",
                           limit_flags::kPixels),
              "the resolution 10000 x 10000 is 100000000 pixels, over the limit of 33554432 "
              "pixels (raise it with --max-pixels)");
    EXPECT_EQ(LimitMessage("--spp", 5, 4, "", limit_flags::kSpp),
              "--spp is 5, over the limit of 4 (raise it with --max-spp)");
}

TEST(Limits, CheckThrowsOnlyAboveTheLimit) {
    EXPECT_NO_THROW(CheckLimit("keys", 10, 10, "keys", limit_flags::kKeys));
    EXPECT_THROW(CheckLimit("keys", 11, 10, "keys", limit_flags::kKeys), LimitError);
}

TEST(Limits, DefaultsAllowCommonWorkAndRejectAHundredMillionPixels) {
    const ResourceLimits limits;
    EXPECT_GE(limits.max_pixels, std::int64_t{7680} * 4320);  // 8K UHD
    EXPECT_LT(limits.max_pixels, std::int64_t{10000} * 10000);
    EXPECT_GE(limits.max_frames, 86400);  // an hour at 24 fps
}

}  // namespace
}  // namespace smear
