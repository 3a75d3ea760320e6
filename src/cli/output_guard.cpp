#include "cli/output_guard.h"

#include <fmt/format.h>

#include <stdexcept>
#include <system_error>

namespace smear::cli {
namespace fs = std::filesystem;

std::vector<InputFile> SceneInputs(const scene::Scene& scene) {
    std::vector<InputFile> inputs;
    if (!scene.path.empty()) inputs.push_back({scene.path, "the scene file"});
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        if (scene.meshes[m].path.empty()) continue;
        std::string users;
        for (const scene::Object& o : scene.objects)
            if (o.mesh == static_cast<int>(m))
                users += fmt::format("{}\"{}\"", users.empty() ? "" : ", ", o.name);
        inputs.push_back({scene.meshes[m].path,
                          users.empty() ? "a mesh" : fmt::format("the mesh of object {}", users)});
    }
    for (const scene::Light& l : scene.lights)
        if (!l.map_path.empty()) inputs.push_back({l.map_path, "the environment map"});
    for (const std::string& f : scene.source_files) inputs.push_back({f, "an imported file"});
    return inputs;
}

namespace {

// Absolute, with "..", "." and every symbolic link of the existing prefix
// resolved; empty when the path cannot be resolved.
fs::path Canonical(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? fs::path() : p;
}

}  // namespace

InputGuard::InputGuard(std::vector<InputFile> inputs) : inputs_(std::move(inputs)) {
    for (const InputFile& input : inputs_) canonical_.push_back(Canonical(input.path));
}

void InputGuard::Refuse(const std::string& output, std::string_view output_what) const {
    const fs::path out = Canonical(output);
    std::error_code ec;
    const bool exists = fs::exists(output, ec);
    for (size_t i = 0; i < inputs_.size(); ++i) {
        const bool same = (!out.empty() && out == canonical_[i]) ||
                          (exists && fs::equivalent(output, inputs_[i].path, ec));
        if (same)
            throw std::invalid_argument(fmt::format(
                "{} {} is {} ({}); writing it would destroy an input: choose another output",
                output_what, output, inputs_[i].what, inputs_[i].path));
    }
}

}  // namespace smear::cli
