#include "util/progress.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

namespace smear {

Progress::Progress(Style style, int frame_count, std::FILE* out)
    : style_(style), out_(out), frame_count_(frame_count), sequence_start_(Clock::now()) {
    if (style_ == Style::Auto) style_ = isatty(fileno(out_)) ? Style::Live : Style::Plain;
}

void Progress::StartFrame(int frame, int tile_count) {
    frame_ = frame;
    tile_count_ = tile_count > 0 ? tile_count : 1;
    tiles_done_ = 0;
    rays_ = 0;
    frame_start_ = Clock::now();
    if (style_ == Style::Live) DrawBar();
}

void Progress::TileDone(uint64_t rays) {
    tiles_done_.fetch_add(1, std::memory_order_relaxed);
    rays_.fetch_add(rays, std::memory_order_relaxed);
    if (style_ != Style::Live) return;
    const int64_t now =
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
            .count();
    int64_t last = last_draw_ns_.load(std::memory_order_relaxed);
    if (now - last < 100'000'000) return;
    if (!last_draw_ns_.compare_exchange_strong(last, now)) return;  // another thread draws
    std::lock_guard<std::mutex> lock(draw_mutex_);
    DrawBar();
}

void Progress::DrawBar() {
    const double elapsed = std::chrono::duration<double>(Clock::now() - frame_start_).count();
    const double fraction = static_cast<double>(tiles_done_.load()) / tile_count_;
    const double mrays = elapsed > 0 ? static_cast<double>(rays_.load()) / elapsed * 1e-6 : 0.0;
    const double sequence_elapsed =
        std::chrono::duration<double>(Clock::now() - sequence_start_).count();
    const double frames_equivalent = frames_done_ + fraction;
    std::string eta = "--";
    if (frames_equivalent > 0.05) {
        double remaining =
            sequence_elapsed / frames_equivalent * (frame_count_ - frames_equivalent);
        eta = fmt::format("{}:{:02}", static_cast<int>(remaining) / 60,
                          static_cast<int>(remaining) % 60);
    }
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    fmt::print(out_, "\r\033[Kframe {} ({}/{}) [{}{}] {:3.0f}%  {:.1f} Mrays/s  ETA {}", frame_,
               frames_done_ + 1, frame_count_, std::string(filled, '#'),
               std::string(kWidth - filled, '.'), fraction * 100.0, mrays, eta);
    std::fflush(out_);
}

void Progress::ClearBar() {
    if (style_ == Style::Live) fmt::print(out_, "\r\033[K");
}

void Progress::EndFrame(const std::string& summary) {
    ++frames_done_;
    if (style_ == Style::Quiet) return;
    std::lock_guard<std::mutex> lock(draw_mutex_);
    ClearBar();
    fmt::print(out_, "{}\n", summary);
    std::fflush(out_);
}

void Progress::Message(const std::string& line) {
    std::lock_guard<std::mutex> lock(draw_mutex_);
    ClearBar();
    fmt::print(out_, "{}\n", line);
    std::fflush(out_);
}

uint64_t PeakRssBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<uint64_t>(usage.ru_maxrss) * 1024u;  // Linux reports kilobytes
}

uint64_t CurrentRssBytes() {
    std::ifstream statm("/proc/self/statm");
    uint64_t size = 0, resident = 0;
    if (!(statm >> size >> resident)) return 0;
    return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace smear
