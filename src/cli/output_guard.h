#pragma once
// No output may replace a file the command reads: an --out pattern (or a
// scene's output setting) that expands to the scene file, a mesh, an
// environment map, an imported glTF file or a diff input is refused before
// any work is done, instead of destroying the input on the first frame.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace smear::cli {

struct InputFile {
    std::string path;
    std::string what;  // "the scene file", "the mesh of object \"top\"", ...
};

// Every file a render of `scene` reads.
std::vector<InputFile> SceneInputs(const scene::Scene& scene);

class InputGuard {
public:
    explicit InputGuard(std::vector<InputFile> inputs);
    // Throws std::invalid_argument when `output` is the same file as an input
    // (after resolving "..", symbolic links and, for files that exist, hard
    // links), e.g. "frame 1's output /s/meshes/top.obj is the mesh of object
    // "top" (...); writing it would destroy an input: choose another output".
    void Refuse(const std::string& output, std::string_view output_what) const;

private:
    std::vector<InputFile> inputs_;
    std::vector<std::filesystem::path> canonical_;
};

}  // namespace smear::cli
