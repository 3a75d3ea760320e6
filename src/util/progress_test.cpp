#include "util/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace smear {
namespace {

std::string Contents(std::FILE* f) {
    std::rewind(f);
    std::string text;
    char buffer[256];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    return text;
}

TEST(Progress, PlainStyleWritesOneLinePerFrameAndNoControlCharacters) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        Progress progress(Progress::Style::Auto, 2, f);  // a file is not a terminal
        EXPECT_FALSE(progress.live());
        for (int frame : {1, 2}) {
            progress.StartFrame(frame, 4);
            for (int t = 0; t < 4; ++t) progress.TileDone(1000);
            progress.EndFrame("frame " + std::to_string(frame) + " done");
        }
    }
    EXPECT_EQ(Contents(f), "frame 1 done\nframe 2 done\n");
    std::fclose(f);
}

TEST(Progress, QuietStyleWritesOnlyMessages) {
    std::FILE* f = std::tmpfile();
    Progress progress(Progress::Style::Quiet, 1, f);
    progress.StartFrame(1, 1);
    progress.TileDone(1);
    progress.EndFrame("frame 1 done");
    progress.Message("warning: something");
    EXPECT_EQ(Contents(f), "warning: something\n");
    std::fclose(f);
}

TEST(Rss, PeakIsAtLeastCurrentAndGrowsWithTouchedMemory) {
    const uint64_t before = PeakRssBytes();
    std::vector<char> block(64u << 20, 1);  // 64 MiB, every page touched
    const uint64_t after = PeakRssBytes();
    EXPECT_GE(after, before);
    EXPECT_GE(after, CurrentRssBytes() / 2);  // statm and rusage round differently
    EXPECT_GE(after, 64u << 20);
    EXPECT_EQ(block[12345], 1);
}

}  // namespace
}  // namespace smear
