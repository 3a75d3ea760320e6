#pragma once
// The state of a rendered frame file, as `smear farm status` and a resuming
// render see it: a frame counts as complete only when its file reads back in
// full and says it is that frame of that render (its smear/hash metadata).
// Anything else is re-rendered, never trusted.

#include <optional>
#include <string>
#include <vector>

namespace smear::image {

enum class FrameState {
    Complete,  // reads cleanly, is frame `frame`, and carries the expected hash
    Missing,   // no file
    Damaged,   // unreadable, truncated, or not a smear frame (no smear/hash)
    Stale,     // a smear frame of another scene or other settings (hash differs)
};

const char* FrameStateName(FrameState state);  // "complete", "missing", ...

struct FrameStatus {
    int frame = 0;
    std::string path;
    FrameState state = FrameState::Missing;
    std::string hash;    // the file's smear/hash, when it has one
    std::string detail;  // why it is damaged or stale, for messages
};

// Checks one file. With no `expected_hash`, any smear frame that reads cleanly
// and names this frame number is complete.
FrameStatus CheckFrameFile(const std::string& path, int frame,
                           const std::optional<std::string>& expected_hash);

// Checks frames[i] at paths[i]. With no `expected_hash`, the hash most of the
// readable frames carry is taken as the render's, so frames left over from an
// earlier version of the shot show up as stale.
std::vector<FrameStatus> CheckFrameFiles(const std::vector<int>& frames,
                                         const std::vector<std::string>& paths,
                                         const std::optional<std::string>& expected_hash);

}  // namespace smear::image
