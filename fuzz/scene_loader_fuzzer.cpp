// libFuzzer target: TOML text -> LoadSceneFromString -> a validated scene.
// The loader may only reject its input with DiagnosticError; whatever it
// accepts must pass CheckLoadedScene. Mesh paths resolve against a scratch
// folder holding copies of scenes/meshes, so seeds taken from scenes/*.toml
// load their meshes too.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string_view>

#include "fuzz/fuzz_support.h"
#include "fuzz/scene_checks.h"
#include "scene/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace smear;
    static const std::string scene_path = (fuzz::ScratchDir() / "fuzz.toml").string();
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    fuzz::LoadAndCheck(text, scene_path);
    return 0;
}
