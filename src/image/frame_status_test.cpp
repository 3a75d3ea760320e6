#include "image/frame_status.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "image/exr_output.h"
#include "util/test_temp_dir.h"

namespace smear::image {
namespace {
namespace fs = std::filesystem;

class FrameStatusTest : public ::testing::Test {
protected:
    // A 4x2 frame as smear writes them: colour plus the two attributes the check reads.
    std::string WriteFrame(const std::string& name, int frame, const std::string& hash) {
        ExrFrame f;
        f.width = 4;
        f.height = 2;
        for (const char* c : {"R", "G", "B"})
            f.channels.push_back({c, std::vector<float>(8, 0.5f)});
        f.attributes.push_back({"smear/frame", frame});
        if (!hash.empty()) f.attributes.push_back({"smear/hash", hash});
        const std::string path = (dir_ / name).string();
        WriteExrAtomic(path, f);
        return path;
    }
    test::TempDir dir_{"frame_status"};
};

TEST_F(FrameStatusTest, EachStateIsRecognised) {
    const std::string good = WriteFrame("good.exr", 3, "aaaa");
    const std::string no_hash = WriteFrame("foreign.exr", 3, "");
    const std::string truncated = WriteFrame("cut.exr", 3, "aaaa");
    fs::resize_file(truncated, fs::file_size(truncated) / 2);  // what a killed writer leaves
    const std::string garbage = (dir_ / "garbage.exr").string();
    std::ofstream(garbage) << "not an image";

    struct Case {
        std::string path;
        int frame;
        std::optional<std::string> expected;
        FrameState want;
    };
    const Case cases[] = {
        {good, 3, std::nullopt, FrameState::Complete},
        {good, 3, "aaaa", FrameState::Complete},
        {good, 3, "bbbb", FrameState::Stale},
        {good, 4, std::nullopt, FrameState::Damaged},  // right file name, wrong frame inside
        {no_hash, 3, std::nullopt, FrameState::Damaged},
        {truncated, 3, std::nullopt, FrameState::Damaged},
        {garbage, 3, std::nullopt, FrameState::Damaged},
        {(dir_ / "absent.exr").string(), 3, std::nullopt, FrameState::Missing},
    };
    for (const Case& c : cases) {
        const FrameStatus s = CheckFrameFile(c.path, c.frame, c.expected);
        EXPECT_EQ(s.state, c.want) << c.path << " frame " << c.frame << ": "
                                   << FrameStateName(s.state) << " (" << s.detail << ")";
        if (c.want == FrameState::Damaged || c.want == FrameState::Stale) {
            EXPECT_FALSE(s.detail.empty()) << c.path;
        }
    }
}

TEST_F(FrameStatusTest, WithoutAnExpectedHashTheMajorityDecides) {
    std::vector<int> frames;
    std::vector<std::string> paths;
    for (int f = 1; f <= 5; ++f) {
        frames.push_back(f);
        // Frame 2 is left over from an earlier version of the shot.
        paths.push_back(WriteFrame("f" + std::to_string(f) + ".exr", f, f == 2 ? "old" : "new"));
    }
    frames.push_back(6);
    paths.push_back((dir_ / "f6.exr").string());
    const std::vector<FrameStatus> s = CheckFrameFiles(frames, paths, std::nullopt);
    const FrameState want[] = {FrameState::Complete, FrameState::Stale,    FrameState::Complete,
                               FrameState::Complete, FrameState::Complete, FrameState::Missing};
    ASSERT_EQ(s.size(), std::size(want));
    for (size_t i = 0; i < s.size(); ++i)
        EXPECT_EQ(s[i].state, want[i]) << "frame " << frames[i] << ": " << s[i].detail;
}

}  // namespace
}  // namespace smear::image
