#include "util/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "util/test_temp_dir.h"

namespace smear {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, CommitMovesTheFileIntoPlaceAndCreatesFolders) {
    const test::TempDir dir("atomic_commit");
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
}

TEST(AtomicFile, AbandonedWriteLeavesNothingAndKeepsTheOldFile) {
    const test::TempDir dir("atomic_abandon");
    fs::path target = dir / "frame.exr";
    std::ofstream(target) << "old";
    {
        AtomicFile file(target.string());
        std::ofstream(file.temp_path()) << "half a fra";
        // No Commit(): as if the writer threw.
    }
    EXPECT_EQ(fs::file_size(target), 3u);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, UnwritableFolderFailsBeforeAnyWork) {
    if (geteuid() == 0) {
        // Root ignores permission bits; a path under a regular file fails for everyone.
        const test::TempDir dir("atomic_unwritable");
        std::ofstream(dir / "file") << "x";
        EXPECT_THROW(AtomicFile((dir / "file" / "frame.exr").string()), std::runtime_error);
        return;
    }
    const test::TempDir dir("atomic_readonly");
    chmod(dir.path().c_str(), 0555);
    EXPECT_THROW(AtomicFile((dir / "frame.exr").string()), std::runtime_error);
    chmod(dir.path().c_str(), 0755);
}

}  // namespace
}  // namespace smear
