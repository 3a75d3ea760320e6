#include "util/test_temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace smear::test {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

TEST(TempDir, EachInstanceIsItsOwnFolderUnderTheSystemTempDirNamedByItsTag) {
    const TempDir a("same_tag");
    const TempDir b("same_tag");
    EXPECT_NE(a.path(), b.path());
    for (const TempDir* dir : {&a, &b}) {
        EXPECT_TRUE(fs::is_directory(dir->path()));
        EXPECT_EQ(dir->path().parent_path(), fs::temp_directory_path());
        EXPECT_EQ(dir->path().filename().string().rfind("smear_same_tag_", 0), 0u) << dir->path();
    }
    // mkdtemp's mode: only the owner may enter.
    struct stat st {};
    ASSERT_EQ(::stat(a.path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0700u);
}

TEST(TempDir, ASlashInTheTagStaysInTheFolderName) {
    const TempDir dir("Suite/Case/0");
    EXPECT_EQ(dir.path().parent_path(), fs::temp_directory_path());
    EXPECT_EQ(dir.path().filename().string().rfind("smear_Suite_Case_0_", 0), 0u) << dir.path();
}

TEST(TempDir, TheDestructorRemovesEverythingInside) {
    fs::path kept;
    {
        const TempDir dir("remove");
        kept = dir.path();
        dir.Write("a/b/c.txt", "deep");
        fs::create_directories(dir / "empty" / "folders");
    }
    EXPECT_FALSE(fs::exists(kept));
}

TEST(TempDir, WriteCreatesTheFoldersAndReturnsThePath) {
    const TempDir dir("write");
    const std::string bytes("bin\0ary\n", 8);
    const std::string path = dir.Write("sub/folder/f.bin", bytes);
    EXPECT_EQ(fs::path(path), dir / "sub/folder/f.bin");
    EXPECT_EQ(Slurp(path), bytes);
    dir.Write("sub/folder/f.bin", "short");
    EXPECT_EQ(Slurp(path), "short") << "rewritten, not appended";
    // A path under a file cannot be written: an exception, not a silent no-op.
    EXPECT_THROW(dir.Write("sub/folder/f.bin/x", "y"), std::runtime_error);
}

TEST(TempDir, KeepLeavesTheFolderInPlace) {
    fs::path kept;
    {
        TempDir dir("keep");
        kept = dir.path();
        dir.Write("report.txt", "what the failed test wrote");
        dir.Keep();
    }
    EXPECT_EQ(Slurp(kept / "report.txt"), "what the failed test wrote");
    fs::remove_all(kept);
}

TEST(TempDir, AMovedFolderBelongsToItsNewOwner) {
    fs::path path;
    std::optional<TempDir> owner;
    {
        TempDir dir("move");
        path = dir.path();
        owner.emplace(std::move(dir));
        EXPECT_TRUE(dir.path().empty());  // NOLINT(bugprone-use-after-move): what a move leaves
    }
    EXPECT_TRUE(fs::is_directory(path)) << "the moved-from TempDir removed it";
    EXPECT_EQ(owner->path(), path);
    owner.reset();
    EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace smear::test
