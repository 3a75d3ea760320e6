#include "util/frame_pattern.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace smear {
namespace {

TEST(ExpandFramePattern, TableOfCases) {
    struct Case {
        const char* pattern;
        int frame;
        const char* expected;
    };
    const Case cases[] = {
        {"out/spin.####.exr", 7, "out/spin.0007.exr"},
        {"out/spin.####.exr", 12345, "out/spin.12345.exr"},
        {"spin.#.exr", 42, "spin.42.exr"},
        {"spin.%04d.exr", 7, "spin.0007.exr"},
        {"spin.%d.exr", 7, "spin.7.exr"},
        {"100%%/spin.%03d.exr", 5, "100%/spin.005.exr"},
        {"spin.####.exr", -1, "spin.-0001.exr"},
        {"f####", 0, "f0000"},
    };
    for (const Case& c : cases)
        EXPECT_EQ(ExpandFramePattern(c.pattern, c.frame), c.expected) << c.pattern;
}

TEST(ValidateFramePattern, RejectsPatternsWithoutExactlyOneFrameNumber) {
    const char* bad[] = {"out/spin.exr", "a.##.b.##.exr", "a.%4d.exr",
                         "a.%x.exr",     "a.%04d.%d.exr", "50%.exr"};
    for (const char* pattern : bad) {
        EXPECT_THROW(ValidateFramePattern(pattern), std::invalid_argument) << pattern;
    }
    try {
        ValidateFramePattern("out/spin.exr");
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("no frame number"), std::string::npos);
    }
}

}  // namespace
}  // namespace smear
