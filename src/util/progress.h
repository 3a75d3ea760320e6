#pragma once
// Progress on stderr: a live bar (frame, percent of tiles, rays/s, ETA) when
// stderr is a terminal; one plain line per finished frame otherwise, so logs
// and CI stay readable.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace smear {

class Progress {
  public:
    enum class Style { Auto, Live, Plain, Quiet };
    // `frame_count`: frames this process will render (for the sequence ETA).
    Progress(Style style, int frame_count, std::FILE* out = stderr);

    void StartFrame(int frame, int tile_count);
    // Thread-safe; redraws the live bar at most ~10 times a second.
    void TileDone(uint64_t rays);
    void EndFrame(const std::string& summary);
    // A line that must be seen whatever the style (warnings, the final report).
    void Message(const std::string& line);

    bool live() const { return style_ == Style::Live; }

  private:
    using Clock = std::chrono::steady_clock;
    Style style_;
    std::FILE* out_;
    int frame_count_;
    int frames_done_ = 0;
    int frame_ = 0;
    int tile_count_ = 1;
    std::atomic<int> tiles_done_{0};
    std::atomic<uint64_t> rays_{0};
    Clock::time_point sequence_start_;
    Clock::time_point frame_start_;
    std::atomic<int64_t> last_draw_ns_{0};
    std::mutex draw_mutex_;
    void DrawBar();
    void ClearBar();
};

// Peak resident set size of this process so far, in bytes (from getrusage).
uint64_t PeakRssBytes();
// Current resident set size in bytes (from /proc/self/statm), 0 if unknown.
uint64_t CurrentRssBytes();

}  // namespace smear
