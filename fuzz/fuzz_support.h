#pragma once
// Shared by the fuzz targets: a private scratch folder per fuzzing process,
// the repository's meshes copied into it (so seeds from scenes/ load their
// meshes), and the checks that turn a silent bad value into a crash report.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "anim/transform.h"
#include "util/test_temp_dir.h"

namespace smear::fuzz {

// Prints `what` and aborts, so libFuzzer records the input as a crash.
[[noreturn]] inline void Fail(const std::string& what) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
}

inline bool IsFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline bool IsFinite(const anim::Transform& t) {
    return IsFinite(t.translation) && IsFinite(t.scale) && std::isfinite(t.rotation.w) &&
           std::isfinite(t.rotation.x) && std::isfinite(t.rotation.y) &&
           std::isfinite(t.rotation.z);
}

// A folder under the system temp dir, unique to this process (libFuzzer's
// -fork and -jobs modes run several), holding meshes/ with the repository's
// OBJ and MTL files plus the two the broken-scene tests use. Removed at exit.
inline const std::filesystem::path& ScratchDir() {
    static const test::TempDir dir = [] {
        namespace fs = std::filesystem;
        test::TempDir d("fuzz");
        std::error_code ec;
        fs::create_directories(d / "meshes", ec);
        for (const auto& entry :
             fs::directory_iterator(fs::path(SMEAR_SOURCE_DIR) / "scenes" / "meshes", ec)) {
            const std::string ext = entry.path().extension().string();
            if (ext == ".obj" || ext == ".mtl")
                fs::copy_file(entry.path(), d / "meshes" / entry.path().filename(),
                              fs::copy_options::overwrite_existing, ec);
        }
        d.Write("meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        d.Write("meshes/empty.obj", "v 0 0 0\n");
        return d;
    }();
    return dir.path();
}

inline void WriteFile(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace smear::fuzz
