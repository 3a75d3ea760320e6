#include "util/atomic_file.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace smear {
namespace {

namespace fs = std::filesystem;

fs::path FreshFolder(const char* name) {
    fs::path dir = fs::temp_directory_path() / fmt::format("smear-atomic-{}-{}", name, getpid());
    fs::remove_all(dir);
    return dir;
}

TEST(AtomicFile, CommitMovesTheFileIntoPlaceAndCreatesFolders) {
    fs::path dir = FreshFolder("commit");
    fs::path target = dir / "a" / "b" / "frame.0001.exr";
    {
        AtomicFile file(target.string());
        EXPECT_EQ(fs::path(file.temp_path()).parent_path(), target.parent_path());
        EXPECT_EQ(fs::path(file.temp_path()).extension(), ".exr");
        std::ofstream(file.temp_path()) << "pixels";
        EXPECT_FALSE(fs::exists(target));
        file.Commit();
    }
    ASSERT_TRUE(fs::exists(target));
    EXPECT_EQ(fs::file_size(target), 6u);
    EXPECT_EQ(std::distance(fs::directory_iterator(target.parent_path()), fs::directory_iterator{}),
              1);
    fs::remove_all(dir);
}

TEST(AtomicFile, AbandonedWriteLeavesNothingAndKeepsTheOldFile) {
    fs::path dir = FreshFolder("abandon");
    fs::create_directories(dir);
    fs::path target = dir / "frame.exr";
    std::ofstream(target) << "old";
    {
        AtomicFile file(target.string());
        std::ofstream(file.temp_path()) << "half a fra";
        // No Commit(): as if the writer threw.
    }
    EXPECT_EQ(fs::file_size(target), 3u);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
    fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableFolderFailsBeforeAnyWork) {
    if (geteuid() == 0) {
        // Root ignores permission bits; a path under a regular file fails for everyone.
        fs::path dir = FreshFolder("unwritable");
        fs::create_directories(dir);
        std::ofstream(dir / "file") << "x";
        EXPECT_THROW(AtomicFile((dir / "file" / "frame.exr").string()), std::runtime_error);
        fs::remove_all(dir);
        return;
    }
    fs::path dir = FreshFolder("readonly");
    fs::create_directories(dir);
    chmod(dir.c_str(), 0555);
    EXPECT_THROW(AtomicFile((dir / "frame.exr").string()), std::runtime_error);
    chmod(dir.c_str(), 0755);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace smear
