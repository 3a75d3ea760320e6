#include "util/frame_range.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace smear {
namespace {

TEST(ParseFrameRange, TableOfCases) {
    struct Case {
        const char* text;
        int first, last;
    };
    const Case cases[] = {
        {"12", 12, 12}, {"1-48", 1, 48}, {"-5--1", -5, -1}, {"-3-2", -3, 2}, {"0-0", 0, 0}};
    for (const Case& c : cases) {
        FrameRange r = ParseFrameRange(c.text);
        EXPECT_EQ(r.first, c.first) << c.text;
        EXPECT_EQ(r.last, c.last) << c.text;
    }
    for (const char* bad : {"", "a", "1-", "-", "1-b", "48-1", "1.5", "1-2-3"})
        EXPECT_THROW(ParseFrameRange(bad), std::invalid_argument) << bad;
}

TEST(ParseChunk, AcceptsOnlyOneBasedShares) {
    EXPECT_EQ(ParseChunk("3/8").index, 3);
    EXPECT_EQ(ParseChunk("3/8").count, 8);
    for (const char* bad : {"0/4", "5/4", "1/0", "4", "a/b", "1/-2"})
        EXPECT_THROW(ParseChunk(bad), std::invalid_argument) << bad;
}

TEST(FramesOfChunk, SharesCoverTheRangeOnceWithSizesDifferingByAtMostOne) {
    const FrameRange ranges[] = {{1, 48, 1}, {1, 10, 3}, {-4, 4, 1}, {7, 7, 1}, {1, 3, 1}};
    for (const FrameRange& range : ranges) {
        for (int count : {1, 2, 3, 4, 7, 16}) {
            std::vector<int> seen;
            size_t smallest = SIZE_MAX, largest = 0;
            for (int i = 1; i <= count; ++i) {
                std::vector<int> share = FramesOfChunk(range, {i, count});
                smallest = std::min(smallest, share.size());
                largest = std::max(largest, share.size());
                seen.insert(seen.end(), share.begin(), share.end());
            }
            EXPECT_EQ(seen, FramesOf(range)) << range.first << "-" << range.last << " in " << count;
            EXPECT_LE(largest - smallest, 1u);
        }
    }
    EXPECT_EQ(FramesOf({1, 10, 3}), (std::vector<int>{1, 4, 7, 10}));
    EXPECT_EQ(FramesOfChunk({1, 8, 1}, {2, 4}), (std::vector<int>{3, 4}));
}

}  // namespace
}  // namespace smear
