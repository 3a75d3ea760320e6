#include "util/fileloc.h"

#include <fmt/format.h>

namespace smear {

std::string FileLoc::ToString() const {
    if (line <= 0) return file;
    if (column <= 0) return fmt::format("{}:{}", file, line);
    return fmt::format("{}:{}:{}", file, line, column);
}

static const char* SeverityName(Severity s) {
    switch (s) {
        case Severity::Error:
            return "error";
        case Severity::Warning:
            return "warning";
        case Severity::Note:
            return "note";
    }
    return "error";
}

std::string Diagnostic::ToString() const {
    std::string where = loc.ToString();
    if (where.empty()) return fmt::format("{}: {}", SeverityName(severity), message);
    return fmt::format("{}: {}: {}", where, SeverityName(severity), message);
}

static std::string JoinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const Diagnostic& d : diagnostics) {
        if (!text.empty()) text += '\n';
        text += d.ToString();
    }
    return text;
}

DiagnosticError::DiagnosticError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(JoinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

DiagnosticError::DiagnosticError(Diagnostic diagnostic)
    : DiagnosticError(std::vector<Diagnostic>{std::move(diagnostic)}) {}

}  // namespace smear
