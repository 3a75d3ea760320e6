#pragma once
// Typed, position-aware access to toml++ tables for the scene loader. Every
// getter reports a wrong type or a non-finite number as an error at the key's
// position and returns nothing, so the loader carries on and collects the
// rest of the file's errors.

#include <toml++/toml.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "util/fileloc.h"

namespace smear::scene {

class DiagnosticSink {
public:
    explicit DiagnosticSink(std::string file) : file_(std::move(file)) {}
    const std::string& file() const { return file_; }
    FileLoc At(const toml::source_region& region) const {
        return {file_, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
    }
    void Error(const FileLoc& loc, std::string message) {
        diagnostics_.push_back({Severity::Error, loc, std::move(message)});
    }
    void Warning(const FileLoc& loc, std::string message) {
        diagnostics_.push_back({Severity::Warning, loc, std::move(message)});
    }
    void Add(Diagnostic d) { diagnostics_.push_back(std::move(d)); }
    bool HasErrors() const;
    size_t ErrorCount() const;
    std::vector<Diagnostic>& diagnostics() { return diagnostics_; }

private:
    std::string file_;
    std::vector<Diagnostic> diagnostics_;
};

// "integer 5", "string \"abc\"", "array of 2", "table": for type errors.
std::string DescribeNode(const toml::node& node);
// Shortest round-trip text of a number, always with a '.' or exponent
// ("1.0", "0.5", "1e+30").
std::string FormatNumber(double value);

template <typename E>
struct EnumName {
    std::string_view name;
    E value;
};

class TableReader {
public:
    // `context` prefixes every message ("[render]", "object \"top\" key 2").
    // Keys not in `allowed` are reported at once as unknown, with a "did you
    // mean" suggestion drawn from `allowed`.
    TableReader(const toml::table& table, std::string context, DiagnosticSink& sink,
                std::span<const std::string_view> allowed);

    const toml::table& table() const { return table_; }
    const std::string& context() const { return context_; }
    DiagnosticSink& sink() { return sink_; }
    FileLoc TableLoc() const { return sink_.At(table_.source()); }
    // The key's own position, or the table's when the key is absent.
    FileLoc KeyLoc(std::string_view key) const;
    bool Has(std::string_view key) const { return table_.contains(key); }
    const toml::node* Node(std::string_view key) const { return table_.get(key); }

    void Error(std::string_view key, const std::string& message);
    void Warning(std::string_view key, const std::string& message);
    // "<context>: missing required key \"name\"" at the table's position.
    void Missing(std::string_view key, std::string_view what);

    std::optional<double> Number(std::string_view key);
    std::optional<int64_t> Integer(std::string_view key);
    std::optional<std::string> String(std::string_view key);
    std::optional<bool> Bool(std::string_view key);
    std::optional<glm::dvec3> Vec3(std::string_view key);
    // Numbers of an array of any length.
    std::optional<std::vector<double>> Numbers(std::string_view key);
    // A number that must lie in [lo, hi] (either bound optional).
    std::optional<double> NumberIn(std::string_view key, std::optional<double> lo,
                                   std::optional<double> hi, bool lo_open = false);
    std::optional<int64_t> IntegerIn(std::string_view key, std::optional<int64_t> lo,
                                     std::optional<int64_t> hi);

    template <typename E>
    std::optional<E> Enum(std::string_view key, std::span<const EnumName<E>> names) {
        std::optional<std::string> text = String(key);
        if (!text) return std::nullopt;
        for (const auto& n : names)
            if (n.name == *text) return n.value;
        std::vector<std::string_view> candidates;
        for (const auto& n : names) candidates.push_back(n.name);
        ReportBadEnum(key, *text, candidates);
        return std::nullopt;
    }

    void ReportBadEnum(std::string_view key, std::string_view value,
                       std::span<const std::string_view> candidates);

private:
    const toml::table& table_;
    std::string context_;
    DiagnosticSink& sink_;
};

// Numbers from an array node (integers accepted as floats); reports at `loc`.
std::optional<std::vector<double>> NumbersOf(const toml::node& node, const FileLoc& loc,
                                             const std::string& what, DiagnosticSink& sink);

}  // namespace smear::scene
