#pragma once
// A scratch folder for one test (or one fuzzing process), header only: the
// module tests under src/, the integration tests under tests/ and the fuzz
// targets all have src/ on their include path, so every one includes it as
// "util/test_temp_dir.h" and none is compiled into a library.
//
// mkdtemp makes the name unique per process and per instance, so tests that
// ctest runs in parallel, or two build trees' suites running at once, never
// share a folder; the destructor removes it and everything in it.

#include <stdlib.h>  // mkdtemp (POSIX)

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace smear::test {

class TempDir {
public:
    // The folder is <system temp>/smear_<tag>_XXXXXX; `tag` names the test
    // (a '/', as in parameterised test names, becomes '_').
    explicit TempDir(std::string_view tag) {
        std::string name = "smear_" + std::string(tag) + "_XXXXXX";
        std::replace(name.begin(), name.end(), '/', '_');
        std::string pattern = (std::filesystem::temp_directory_path() / name).string();
        if (::mkdtemp(pattern.data()) == nullptr)
            throw std::system_error(errno, std::generic_category(),
                                    "cannot create the test folder " + pattern);
        path_ = pattern;
    }
    ~TempDir() {
        if (path_.empty()) return;  // moved from
        if (keep_) {
            std::fprintf(stderr, "test folder kept: %s\n", path_.c_str());
            return;
        }
        std::error_code ignored;  // never throws: a destructor may run during unwinding
        std::filesystem::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    // Movable so a function can fill a folder and return it.
    TempDir(TempDir&& other) noexcept : path_(std::exchange(other.path_, {})), keep_(other.keep_) {}
    TempDir& operator=(TempDir&&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::filesystem::path& name) const {
        return path_ / name;
    }

    // Writes `bytes` to `name` inside the folder, creating the folders on the
    // way, and returns the file's path. Throws when the file cannot be
    // written, so a test never goes on with an input that is not there.
    std::string Write(const std::filesystem::path& name, std::string_view bytes) const {
        const std::filesystem::path file = path_ / name;
        std::error_code ec;
        std::filesystem::create_directories(file.parent_path(), ec);
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) throw std::runtime_error("cannot write the test file " + file.string());
        return file.string();
    }

    // Leaves the folder in place (its path on stderr) for reading what a
    // failed test wrote, e.g. from TearDown when HasFailure().
    void Keep() { keep_ = true; }

private:
    std::filesystem::path path_;
    bool keep_ = false;
};

}  // namespace smear::test
