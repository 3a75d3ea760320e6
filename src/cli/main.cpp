// smear: render keyframed meshes into motion-blurred OpenEXR sequences.

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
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
    return fmt::format("smear {}\n  Embree {}\n  OpenImageIO {}", SMEAR_VERSION, RTC_VERSION_STRING,
                       OIIO::openimageio_version() / 10000 == 0
                           ? std::string(OIIO_VERSION_STRING)
                           : fmt::format("{}.{}.{}", OIIO::openimageio_version() / 10000,
                                         OIIO::openimageio_version() / 100 % 100,
                                         OIIO::openimageio_version() % 100));
}

}  // namespace

CommandRegistrar::CommandRegistrar(int order, AddCommand add) { Registry().emplace_back(order, add); }

void SetExitCode(int code) { g_exit_code = code; }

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
    app.set_version_flag("--version", VersionText(), "Print smear's version and the Embree and OpenImageIO versions it uses");
    app.require_subcommand(1);
    app.fallthrough(false);

    auto commands = Registry();
    std::stable_sort(commands.begin(), commands.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [order, add] : commands) add(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const smear::DiagnosticError& e) {
        for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.ToString().c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smear: error: %s\n", e.what());
        return 1;
    }
    return g_exit_code;
}
