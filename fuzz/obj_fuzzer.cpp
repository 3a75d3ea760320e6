// libFuzzer target: an OBJ (and optionally its .mtl and the scene naming it)
// through the scene loader, as `smear validate` and `smear render` read them.
//
// Input layout: [TOML "\n%%obj\n"] OBJ ["\n%%mtl\n" MTL]. Without the TOML
// part a fixed scene with one object using the mesh is used. The OBJ goes to
// meshes/fuzz.obj and the MTL to meshes/fuzz.mtl in the scratch folder, so an
// OBJ line `mtllib fuzz.mtl` picks the MTL up the way a real file would.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.h"
#include "fuzz/scene_checks.h"

namespace {

constexpr std::string_view kObjMarker = "\n%%obj\n";
constexpr std::string_view kMtlMarker = "\n%%mtl\n";
constexpr std::string_view kDefaultScene =
    "format = 1\n"
    "[render]\nframes = [0, 24]\n"
    "[camera]\nfov_deg = 40\nposition = [0, 0, 5]\n"
    "[[object]]\nname = \"fuzzed\"\nmesh = \"meshes/fuzz.obj\"\n"
    "  [[object.key]]\n  time = 0\n"
    "  [[object.key]]\n  time = 1\n  position = [1, 0, 0]\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace smear;
    static const std::filesystem::path dir = fuzz::ScratchDir();
    static const std::string scene_path = (dir / "fuzz.toml").string();
    std::string_view input(reinterpret_cast<const char*>(data), size);

    std::string_view toml = kDefaultScene;
    if (const size_t at = input.find(kObjMarker); at != std::string_view::npos) {
        toml = input.substr(0, at);
        input.remove_prefix(at + kObjMarker.size());
    }
    std::string_view obj = input, mtl;
    if (const size_t at = input.find(kMtlMarker); at != std::string_view::npos) {
        obj = input.substr(0, at);
        mtl = input.substr(at + kMtlMarker.size());
    }
    fuzz::WriteFile(dir / "meshes" / "fuzz.obj", obj);
    fuzz::WriteFile(dir / "meshes" / "fuzz.mtl", mtl);
    fuzz::LoadAndCheck(toml, scene_path);
    return 0;
}
