#pragma once
// Preview movies: 8-bit RGB frames piped into ffmpeg, encoded as H.264 in an
// MP4 that plays everywhere (yuv420p, +faststart). ffmpeg runs in its own
// process group, so a Ctrl-C meant for smear does not end it mid-file; smear
// decides whether the movie is finished or thrown away.

#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "util/atomic_file.h"

namespace smear::image {

// The first executable file called `name` in the folders of $PATH, or "".
std::string FindExecutable(const std::string& name);

// Throws std::runtime_error saying what to install when ffmpeg is not on PATH
// or was built without the libx264 encoder. Returns ffmpeg's path.
std::string RequireH264Encoder();

class PreviewVideo {
public:
    // Starts ffmpeg writing a temporary file beside `path`. `fps` is the
    // playback rate. Throws std::runtime_error when ffmpeg cannot be started.
    PreviewVideo(const std::string& ffmpeg, std::string path, int width, int height, double fps);
    // Without Finish(): stops ffmpeg and removes the temporary file.
    ~PreviewVideo();
    PreviewVideo(const PreviewVideo&) = delete;
    PreviewVideo& operator=(const PreviewVideo&) = delete;

    // Interleaved 8-bit RGB, width * height * 3 bytes, rows top to bottom.
    void AddFrame(const std::vector<std::uint8_t>& rgb8);
    // Waits for ffmpeg and moves the movie into place; throws with ffmpeg's
    // own message when it failed.
    void Finish();
    int frames() const { return frames_; }

private:
    std::string ErrorLog() const;
    void Stop();

    std::string path_;
    int width_;
    int height_;
    int frames_ = 0;
    std::unique_ptr<AtomicFile> file_;
    std::FILE* log_ = nullptr;  // ffmpeg's stderr
    int pipe_ = -1;             // ffmpeg's stdin
    pid_t pid_ = -1;
};

}  // namespace smear::image
