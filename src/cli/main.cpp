// smear: render keyframed meshes into motion-blurred OpenEXR sequences.

// The header alone: smear loads OpenImageIO only for non-EXR files
// (image/oiio_plugin.h), so --version reports the version it was built with.
#include <OpenImageIO/oiioversion.h>
#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/command.h"
#include "util/fileloc.h"

#ifndef SMEAR_VERSION
#define SMEAR_VERSION "unknown"
#endif

namespace smear::cli {
namespace {

std::vector<std::pair<int, AddCommand>>& Registry() {
    static std::vector<std::pair<int, AddCommand>> commands;
    return commands;
}

int g_exit_code = 0;

std::string VersionText() {
    return fmt::format("smear {}\n  Embree {}\n  OpenImageIO {} (plugin, loaded for non-EXR images)",
                       SMEAR_VERSION, RTC_VERSION_STRING, OIIO_VERSION_STRING);
}

}  // namespace

CommandRegistrar::CommandRegistrar(int order, AddCommand add) {
    Registry().emplace_back(order, add);
}

void SetExitCode(int code) {
    g_exit_code = code;
}

}  // namespace smear::cli

int main(int argc, char** argv) {
    using namespace smear::cli;
    // A write past `ulimit -f` (or a filesystem's file-size limit) raises
    // SIGXFSZ, whose default action kills the process mid-write and leaves
    // the temporary file behind. Ignored, the write fails with EFBIG instead
    // and takes the ordinary error path: a message, the temporary removed.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{
        "smear renders scene files of keyframed meshes into motion-blurred OpenEXR image "
        "sequences.\nRun `smear COMMAND --help` for a command's options.",
        "smear"};
    app.set_version_flag("--version", VersionText(),
                         "Print smear's version and the Embree and OpenImageIO versions it uses");
    app.require_subcommand(1);
    app.fallthrough(false);

    auto commands = Registry();
    std::stable_sort(commands.begin(), commands.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [order, add] : commands) add(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version are "errors" to CLI11 that exit 0. A real
        // usage error exits like every other error (1), not with CLI11's own
        // codes (105-109), except in `smear diff`, whose 1 means "warn": a
        // script accepting warnings must not accept a mistyped option.
        const int cli11_code = app.exit(e);
        if (cli11_code == 0) return 0;
        return argc > 1 && std::string_view(argv[1]) == "diff" ? 4 : 1;
    } catch (const smear::DiagnosticError& e) {
        for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.ToString().c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smear: error: %s\n", e.what());
        return 1;
    }
    return g_exit_code;
}
