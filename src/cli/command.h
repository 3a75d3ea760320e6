#pragma once
// Each subcommand lives in its own *_command.cpp and registers itself here, so
// adding a command never touches main.cpp.

#include <CLI/CLI.hpp>

namespace smear::cli {

using AddCommand = void (*)(CLI::App& app);

// `order` sorts the subcommands in --help (lower first).
struct CommandRegistrar {
    CommandRegistrar(int order, AddCommand add);
};

// A subcommand's callback sets the process exit code through this (0 if never
// called). Errors that stop a command are thrown instead: DiagnosticError
// prints its diagnostics, any other exception prints "smear: error: ...";
// both exit 1.
void SetExitCode(int code);

}  // namespace smear::cli
