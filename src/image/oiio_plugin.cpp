#include "image/oiio_plugin.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace smear::image {
namespace {

constexpr const char* kPluginFile = "libsmear_oiio_plugin.so";

struct PluginState {
    std::mutex mutex;
    const plugin::Api* api = nullptr;
    std::string failure;  // why loading failed; loading is tried once
    bool tried = false;
    std::int64_t image_mb = 4096;
    int channels = 1024;
    bool limits_set = false;
};

PluginState& State() {
    static PluginState state;
    return state;
}

// Where the plugin may be, first match wins: beside the running binary (the
// build folder's bin/, or an installed bin/), an install layout's lib/smear/,
// then the build tree it was built in (for test programs, which live in other
// folders of the build tree). SMEAR_OIIO_PLUGIN, when set, is the only place.
std::vector<std::string> Candidates() {
    if (const char* explicit_path = std::getenv("SMEAR_OIIO_PLUGIN")) return {explicit_path};
    std::vector<std::string> out;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        out.push_back((exe.parent_path() / kPluginFile).string());
        out.push_back((exe.parent_path().parent_path() / "lib" / "smear" / kPluginFile).string());
    }
#ifdef SMEAR_OIIO_PLUGIN_BUILD_PATH
    out.emplace_back(SMEAR_OIIO_PLUGIN_BUILD_PATH);
#endif
    return out;
}

void Load(PluginState& s) {
    s.tried = true;
    std::string reasons;
    for (const std::string& path : Candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            reasons += fmt::format("; {}: no such file", path);
            continue;
        }
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = ::dlerror();
            reasons += fmt::format("; {}", why ? why : path + ": dlopen failed");
            continue;
        }
        using Entry = const plugin::Api* (*)();
        const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kSmearOiioPluginEntry));
        const plugin::Api* api = entry ? entry() : nullptr;
        if (!api || api->abi_version != plugin::kAbiVersion) {
            reasons += fmt::format("; {}: {}", path,
                                   api ? fmt::format("interface version {}, expected {}",
                                                     api->abi_version, plugin::kAbiVersion)
                                       : std::string("no entry point ") + kSmearOiioPluginEntry);
            ::dlclose(handle);
            continue;
        }
        // Never closed: OpenImageIO's plugins and threads live until exit.
        s.api = api;
        if (s.limits_set) s.api->set_limits(s.image_mb, s.channels);
        return;
    }
    s.failure = reasons.empty() ? std::string("nowhere to look") : reasons.substr(2);
}

}  // namespace

const plugin::Api& OiioPlugin(const std::string& needed_for) {
    PluginState& s = State();
    std::lock_guard lock(s.mutex);
    if (!s.tried) Load(s);
    if (!s.api)
        throw std::runtime_error(fmt::format(
            "{}: not OpenEXR, so reading it needs OpenImageIO through smear's plugin {}, which "
            "cannot be loaded ({})",
            needed_for, kPluginFile, s.failure));
    return *s.api;
}

bool OiioPluginLoaded() {
    PluginState& s = State();
    std::lock_guard lock(s.mutex);
    return s.api != nullptr;
}

void SetOiioLimits(std::int64_t image_mb, int channels) {
    PluginState& s = State();
    std::lock_guard lock(s.mutex);
    s.image_mb = image_mb;
    s.channels = channels;
    s.limits_set = true;
    if (s.api) s.api->set_limits(image_mb, channels);
}

}  // namespace smear::image
