#include "image/frame_status.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "image/image_io.h"

namespace smear::image {

const char* FrameStateName(FrameState state) {
    switch (state) {
        case FrameState::Complete:
            return "complete";
        case FrameState::Missing:
            return "missing";
        case FrameState::Damaged:
            return "damaged";
        case FrameState::Stale:
            return "stale";
    }
    return "unknown";
}

namespace {

// OIIO prints string attributes as they are and numbers in its own format;
// smear writes the frame as an integer attribute.
std::optional<int> ParseFrameAttribute(const std::string& text) {
    try {
        size_t used = 0;
        const int frame = std::stoi(text, &used);
        if (used == text.size()) return frame;
    } catch (const std::exception&) {
    }
    return std::nullopt;
}

// The file's smear/hash and frame, or why it is not a readable smear frame.
FrameStatus Inspect(const std::string& path, int frame) {
    FrameStatus status;
    status.frame = frame;
    status.path = path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        status.state = FrameState::Missing;
        return status;
    }
    std::vector<Image> parts;
    try {
        // Every pixel is read: a file cut short by a killed writer has an
        // intact header, and only reading its last chunk finds that out.
        parts = ReadImageParts(path);
    } catch (const std::exception& e) {
        status.state = FrameState::Damaged;
        status.detail = e.what();
        return status;
    }
    const auto& attributes = parts.front().attributes;
    const auto hash = attributes.find("smear/hash");
    if (hash == attributes.end() || hash->second.empty()) {
        status.state = FrameState::Damaged;
        status.detail = "not a smear frame (no smear/hash metadata)";
        return status;
    }
    status.hash = hash->second;
    const auto frame_attribute = attributes.find("smear/frame");
    const std::optional<int> stored = frame_attribute == attributes.end()
                                          ? std::nullopt
                                          : ParseFrameAttribute(frame_attribute->second);
    if (stored != frame) {
        status.state = FrameState::Damaged;
        status.detail = stored ? fmt::format("holds frame {}, not {}", *stored, frame)
                               : std::string("no smear/frame metadata");
        return status;
    }
    status.state = FrameState::Complete;
    return status;
}

void ApplyExpectedHash(FrameStatus* status, const std::string& expected) {
    if (status->state != FrameState::Complete || status->hash == expected) return;
    status->state = FrameState::Stale;
    status->detail =
        fmt::format("rendered with hash {}, this render's is {}", status->hash, expected);
}

}  // namespace

FrameStatus CheckFrameFile(const std::string& path, int frame,
                           const std::optional<std::string>& expected_hash) {
    FrameStatus status = Inspect(path, frame);
    if (expected_hash) ApplyExpectedHash(&status, *expected_hash);
    return status;
}

std::vector<FrameStatus> CheckFrameFiles(const std::vector<int>& frames,
                                         const std::vector<std::string>& paths,
                                         const std::optional<std::string>& expected_hash) {
    if (frames.size() != paths.size())
        throw std::invalid_argument("CheckFrameFiles: one path per frame");
    std::vector<FrameStatus> statuses;
    statuses.reserve(frames.size());
    for (size_t i = 0; i < frames.size(); ++i) statuses.push_back(Inspect(paths[i], frames[i]));

    std::optional<std::string> expected = expected_hash;
    if (!expected) {
        // The majority hash; ties go to the hash of the earliest frame, so the
        // answer does not depend on map order.
        std::map<std::string, int> votes;
        for (const FrameStatus& s : statuses)
            if (s.state == FrameState::Complete) ++votes[s.hash];
        int best = 0;
        for (const FrameStatus& s : statuses) {
            if (s.state != FrameState::Complete) continue;
            if (votes[s.hash] > best) {
                best = votes[s.hash];
                expected = s.hash;
            }
        }
    }
    if (expected)
        for (FrameStatus& s : statuses) ApplyExpectedHash(&s, *expected);
    return statuses;
}

}  // namespace smear::image
