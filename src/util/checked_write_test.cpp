#include "util/checked_write.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "util/test_temp_dir.h"

namespace smear {
namespace {
namespace fs = std::filesystem;

TEST(CheckedWrite, WritesEveryByte) {
    const test::TempDir dir("checked_write_ok");
    const fs::path path = dir / "bytes.bin";
    std::vector<unsigned char> bytes(100000);
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 7);
    WriteFileChecked(path.string(), bytes);
    std::ifstream in(path, std::ios::binary);
    const std::vector<unsigned char> back((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    EXPECT_EQ(back, bytes);
}

TEST(CheckedWrite, AFileSizeLimitIsAnErrorAndLeavesNoFile) {
    // In a child: RLIMIT_FSIZE (ulimit -f) is per process, and the write
    // past it must fail with EFBIG rather than kill the child (SIGXFSZ).
    const test::TempDir dir("checked_write_limit");
    const fs::path path = dir / "bytes.bin";
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        try {
            WriteFileChecked(path.string(), std::vector<unsigned char>(10000, 1));
            _exit(1);  // no error: wrong
        } catch (const std::system_error& e) {
            const std::string what = e.what();
            const bool names_it = what == "cannot write " + path.string() + ": File too large" &&
                                  e.code() == std::errc::file_too_large;
            _exit(names_it && !fs::exists(path) ? 0 : 2);
        }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error; 2: wrong message or file left";
}

TEST(CheckedWrite, AMissingFolderNamesThePath) {
    const test::TempDir dir("checked_write_missing");
    const std::string path = (dir / "missing" / "x.bin").string();
    try {
        WriteFileChecked(path, std::vector<unsigned char>(4, 0));
        ADD_FAILURE() << "no error";
    } catch (const std::system_error& e) {
        EXPECT_EQ(std::string(e.what()), "cannot create " + path + ": No such file or directory");
    }
}

}  // namespace
}  // namespace smear
