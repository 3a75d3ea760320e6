#include "util/checked_write.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace smear {

void WriteFileChecked(const std::string& path, std::span<const unsigned char> bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create " + path);
    const auto fail = [&](int error, bool opened) {
        if (opened) ::close(fd);
        ::unlink(path.c_str());
        return std::system_error(error, std::generic_category(), "cannot write " + path);
    };
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw fail(n == 0 ? EIO : errno, true);
        done += static_cast<size_t>(n);
    }
    // Delayed allocation can fail only here (ENOSPC on some filesystems).
    if (::fsync(fd) != 0) throw fail(errno, true);
    if (::close(fd) != 0) throw fail(errno, false);
}

}  // namespace smear
