#include "util/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace smear {
namespace {

// Signal handlers may only call async-signal-safe functions, so the paths to
// remove live in fixed arrays, claimed and released under a mutex outside the
// handler and read by the handler without one.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
char g_temp_paths[kSlots][kPathMax];
std::atomic<bool> g_slot_used[kSlots];
std::mutex g_slot_mutex;
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_graceful{false};
std::atomic<unsigned> g_counter{0};

int ClaimSlot(const std::string& path) {
    if (path.size() >= kPathMax) return -1;
    std::lock_guard<std::mutex> lock(g_slot_mutex);
    for (int i = 0; i < kSlots; ++i) {
        if (!g_slot_used[i].load()) {
            std::memcpy(g_temp_paths[i], path.c_str(), path.size() + 1);
            g_slot_used[i].store(true);
            return i;
        }
    }
    return -1;
}

void ReleaseSlot(int slot) {
    if (slot < 0) return;
    std::lock_guard<std::mutex> lock(g_slot_mutex);
    g_slot_used[slot].store(false);
}

void RemoveAllTemporaries() {
    for (int i = 0; i < kSlots; ++i)
        if (g_slot_used[i].load()) unlink(g_temp_paths[i]);
}

extern "C" void OnInterrupt(int sig) {
    if (g_graceful.load() && g_stop_signal.load() == 0) {
        g_stop_signal.store(sig);
        return;
    }
    RemoveAllTemporaries();
    signal(sig, SIG_DFL);
    raise(sig);
}

}  // namespace

AtomicFile::AtomicFile(std::string final_path) : final_path_(std::move(final_path)) {
    namespace fs = std::filesystem;
    fs::path final_fs(final_path_);
    fs::path folder = final_fs.parent_path();
    if (!folder.empty()) {
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec)
            throw std::runtime_error(fmt::format("cannot create output folder \"{}\": {}",
                                                 folder.string(), ec.message()));
    }
    fs::path temp = folder / fmt::format(".{}.tmp-{}-{}{}", final_fs.stem().string(), getpid(),
                                         g_counter.fetch_add(1), final_fs.extension().string());
    temp_path_ = temp.string();
    // Probe now so an unwritable folder fails before any work is done.
    int fd = open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        throw std::runtime_error(fmt::format("cannot write in output folder \"{}\": {}",
                                             folder.empty() ? "." : folder.string(),
                                             std::strerror(errno)));
    close(fd);
    slot_ = ClaimSlot(temp_path_);
}

AtomicFile::~AtomicFile() {
    if (!committed_) unlink(temp_path_.c_str());
    ReleaseSlot(slot_);
}

void AtomicFile::Commit() {
    int fd = open(temp_path_.c_str(), O_RDONLY);
    bool synced = fd >= 0 && fsync(fd) == 0;
    int sync_errno = errno;
    if (fd >= 0) close(fd);
    if (!synced) {
        unlink(temp_path_.c_str());
        throw std::runtime_error(
            fmt::format("cannot write \"{}\": {}", final_path_, std::strerror(sync_errno)));
    }
    if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
        int rename_errno = errno;
        unlink(temp_path_.c_str());
        throw std::runtime_error(fmt::format("cannot move output into place as \"{}\": {}",
                                             final_path_, std::strerror(rename_errno)));
    }
    committed_ = true;
}

void InstallInterruptCleanup(bool graceful) {
    g_graceful.store(graceful);
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool StopRequested() {
    return g_stop_signal.load() != 0;
}
int StopSignal() {
    return g_stop_signal.load();
}

}  // namespace smear
