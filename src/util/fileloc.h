#pragma once
// Source positions carried from the parser to every message, so an error in a
// hand-written scene reads like a compiler diagnostic (pbrt-v4's FileLoc).

#include <stdexcept>
#include <string>
#include <vector>

namespace smear {

struct FileLoc {
    std::string file;
    int line = 0;    // 1-based; 0 means "no position known"
    int column = 0;  // 1-based

    // "scene.toml:14:3", "scene.toml" when there is no line.
    std::string ToString() const;
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
    Severity severity = Severity::Error;
    FileLoc loc;
    std::string message;

    // "scene.toml:14:3: error: object \"top\" key 2: ..."
    std::string ToString() const;
};

// Thrown by loaders after collecting every error they could find in a file,
// so a user fixes them all in one pass rather than one per run.
class DiagnosticError : public std::runtime_error {
  public:
    explicit DiagnosticError(std::vector<Diagnostic> diagnostics);
    explicit DiagnosticError(Diagnostic diagnostic);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

  private:
    std::vector<Diagnostic> diagnostics_;
};

}  // namespace smear
