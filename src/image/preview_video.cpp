#include "image/preview_video.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>

extern char** environ;

namespace smear::image {
namespace {

// Runs `argv` with stdin from `stdin_fd` (-1: /dev/null), stdout to
// `stdout_fd` (-1: /dev/null) and stderr to `stderr_fd` (-1: /dev/null), in a
// process group of its own. Returns the child's pid; throws on failure.
pid_t Spawn(const std::vector<std::string>& argv, int stdin_fd, int stdout_fd, int stderr_fd,
            int close_in_child) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const auto route = [&](int fd, int target, int flags) {
        if (fd >= 0)
            posix_spawn_file_actions_adddup2(&actions, fd, target);
        else
            posix_spawn_file_actions_addopen(&actions, target, "/dev/null", flags, 0);
    };
    route(stdin_fd, 0, O_RDONLY);
    route(stdout_fd, 1, O_WRONLY);
    route(stderr_fd, 2, O_WRONLY);
    if (close_in_child >= 0) posix_spawn_file_actions_addclose(&actions, close_in_child);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attributes, 0);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigdefault(&attributes, &defaults);

    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    const int error =
        posix_spawn(&pid, argv[0].c_str(), &actions, &attributes, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (error != 0)
        throw std::runtime_error(fmt::format("cannot start {}: {}", argv[0], std::strerror(error)));
    return pid;
}

int WaitFor(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return status;
}

}  // namespace

std::string FindExecutable(const std::string& name) {
    const char* path = std::getenv("PATH");
    if (!path) return "";
    std::string_view folders(path);
    while (true) {
        const size_t colon = folders.find(':');
        std::string folder(folders.substr(0, colon));
        if (folder.empty()) folder = ".";
        const std::string candidate = folder + "/" + name;
        struct stat st {};
        if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
            access(candidate.c_str(), X_OK) == 0)
            return candidate;
        if (colon == std::string_view::npos) return "";
        folders.remove_prefix(colon + 1);
    }
}

std::string RequireH264Encoder() {
    const std::string ffmpeg = FindExecutable("ffmpeg");
    if (ffmpeg.empty())
        throw std::runtime_error(
            "--preview needs ffmpeg, which is not on PATH (on Debian: apt-get install ffmpeg)");
    // `ffmpeg -encoders` lists one encoder per line; libx264 must be among them.
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid =
        Spawn({ffmpeg, "-hide_banner", "-loglevel", "error", "-encoders"}, -1, fds[1], -1, fds[0]);
    close(fds[1]);
    std::string listing;
    char buffer[4096];
    ssize_t n;
    while ((n = read(fds[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR))
        if (n > 0) listing.append(buffer, static_cast<size_t>(n));
    close(fds[0]);
    const int status = WaitFor(pid);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error(
            fmt::format("{} -encoders failed; is ffmpeg installed correctly?", ffmpeg));
    if (listing.find(" libx264 ") == std::string::npos)
        throw std::runtime_error(fmt::format(
            "--preview needs ffmpeg with the libx264 H.264 encoder; {} has none", ffmpeg));
    return ffmpeg;
}

PreviewVideo::PreviewVideo(const std::string& ffmpeg, std::string path, int width, int height,
                           double fps)
    : path_(std::move(path)), width_(width), height_(height) {
    if (width <= 0 || height <= 0 || !(fps > 0.0))
        throw std::invalid_argument(
            fmt::format("preview {}: bad size {}x{} or rate {}", path_, width, height, fps));
    file_ = std::make_unique<AtomicFile>(path_);
    log_ = std::tmpfile();
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    // A dead ffmpeg must surface as a write error with its log, not kill smear.
    signal(SIGPIPE, SIG_IGN);
    try {
        pid_ = Spawn({ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f",
                      "rawvideo", "-pix_fmt", "rgb24", "-s", fmt::format("{}x{}", width, height),
                      "-framerate", fmt::format("{}", fps), "-i", "pipe:0",
                      // yuv420p needs even sizes: pad odd ones by a black column/row.
                      "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset",
                      "medium", "-crf", "18", "-pix_fmt", "yuv420p", "-movflags", "+faststart",
                      "-f", "mp4", file_->temp_path()},
                     fds[0], -1, log_ ? fileno(log_) : -1, fds[1]);
    } catch (...) {
        close(fds[0]);
        close(fds[1]);
        throw;
    }
    close(fds[0]);
    pipe_ = fds[1];
    fcntl(pipe_, F_SETFD, FD_CLOEXEC);
}

PreviewVideo::~PreviewVideo() {
    Stop();
    if (log_) std::fclose(log_);
}

void PreviewVideo::Stop() {
    if (pipe_ >= 0) close(pipe_);
    pipe_ = -1;
    if (pid_ > 0) {
        kill(pid_, SIGKILL);
        WaitFor(pid_);
    }
    pid_ = -1;
}

std::string PreviewVideo::ErrorLog() const {
    if (!log_) return "";
    std::string text;
    std::fflush(log_);
    std::rewind(log_);
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, log_)) > 0) text.append(buffer, n);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text.empty() ? "" : ": " + text;
}

void PreviewVideo::AddFrame(const std::vector<std::uint8_t>& rgb8) {
    const size_t expected = 3 * static_cast<size_t>(width_) * static_cast<size_t>(height_);
    if (rgb8.size() != expected)
        throw std::invalid_argument(fmt::format("preview {}: frame of {} bytes, expected {}", path_,
                                                rgb8.size(), expected));
    if (pipe_ < 0) throw std::runtime_error(fmt::format("preview {}: already finished", path_));
    const std::uint8_t* data = rgb8.data();
    size_t left = rgb8.size();
    while (left > 0) {
        const ssize_t n = write(pipe_, data, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = errno;
            close(pipe_);
            pipe_ = -1;
            WaitFor(pid_);
            pid_ = -1;
            throw std::runtime_error(fmt::format("ffmpeg stopped while encoding {} ({}){}", path_,
                                                 std::strerror(error), ErrorLog()));
        }
        data += n;
        left -= static_cast<size_t>(n);
    }
    ++frames_;
}

void PreviewVideo::Finish() {
    if (pid_ < 0) throw std::runtime_error(fmt::format("preview {}: ffmpeg is not running", path_));
    close(pipe_);
    pipe_ = -1;
    const int status = WaitFor(pid_);
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error(fmt::format("ffmpeg failed to encode {}{}", path_, ErrorLog()));
    file_->Commit();
}

}  // namespace smear::image
