#include "scene/toml_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "util/text.h"

namespace smear::scene {

bool DiagnosticSink::HasErrors() const {
    return ErrorCount() > 0;
}

size_t DiagnosticSink::ErrorCount() const {
    return static_cast<size_t>(
        std::count_if(diagnostics_.begin(), diagnostics_.end(),
                      [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

std::string FormatNumber(double value) {
    std::string text = fmt::format("{}", value);
    if (std::isfinite(value) && text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

std::string DescribeNode(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string:
            return fmt::format("string \"{}\"", node.as_string()->get());
        case toml::node_type::integer:
            return fmt::format("integer {}", node.as_integer()->get());
        case toml::node_type::floating_point:
            return fmt::format("floating-point {}", FormatNumber(node.as_floating_point()->get()));
        case toml::node_type::boolean:
            return node.as_boolean()->get() ? "boolean true" : "boolean false";
        case toml::node_type::array:
            return fmt::format("an array of {}", node.as_array()->size());
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time of day";
        case toml::node_type::date_time:
            return "a date-time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

TableReader::TableReader(const toml::table& table, std::string context, DiagnosticSink& sink,
                         std::span<const std::string_view> allowed)
    : table_(table), context_(std::move(context)), sink_(sink) {
    for (auto&& [key, value] : table_) {
        const std::string_view name = key.str();
        if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
        sink_.Error(sink_.At(key.source()), fmt::format("{}: unknown key \"{}\"{}", context_, name,
                                                        DidYouMean(name, allowed)));
    }
}

FileLoc TableReader::KeyLoc(std::string_view key) const {
    for (auto&& [k, v] : table_)
        if (k.str() == key) return sink_.At(k.source());
    return TableLoc();
}

void TableReader::Error(std::string_view key, const std::string& message) {
    sink_.Error(KeyLoc(key), fmt::format("{}: {}", context_, message));
}

void TableReader::Warning(std::string_view key, const std::string& message) {
    sink_.Warning(KeyLoc(key), fmt::format("{}: {}", context_, message));
}

void TableReader::Missing(std::string_view key, std::string_view what) {
    sink_.Error(TableLoc(),
                fmt::format("{}: missing required key \"{}\" ({})", context_, key, what));
}

std::optional<double> TableReader::Number(std::string_view key) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    double value = 0.0;
    if (const auto* i = node->as_integer()) {
        value = static_cast<double>(i->get());
    } else if (const auto* f = node->as_floating_point()) {
        value = f->get();
    } else {
        Error(key, fmt::format("\"{}\" must be a number, got {}", key, DescribeNode(*node)));
        return std::nullopt;
    }
    if (!std::isfinite(value)) {
        Error(key, fmt::format("\"{}\" must be a finite number, got {}", key, FormatNumber(value)));
        return std::nullopt;
    }
    return value;
}

std::optional<int64_t> TableReader::Integer(std::string_view key) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    if (const auto* i = node->as_integer()) return i->get();
    Error(key, fmt::format("\"{}\" must be an integer, got {}", key, DescribeNode(*node)));
    return std::nullopt;
}

std::optional<std::string> TableReader::String(std::string_view key) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    if (const auto* s = node->as_string()) return s->get();
    Error(key, fmt::format("\"{}\" must be a string, got {}", key, DescribeNode(*node)));
    return std::nullopt;
}

std::optional<bool> TableReader::Bool(std::string_view key) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    if (const auto* b = node->as_boolean()) return b->get();
    Error(key, fmt::format("\"{}\" must be true or false, got {}", key, DescribeNode(*node)));
    return std::nullopt;
}

std::optional<std::vector<double>> NumbersOf(const toml::node& node, const FileLoc& loc,
                                             const std::string& what, DiagnosticSink& sink) {
    const toml::array* array = node.as_array();
    if (!array) {
        sink.Error(loc,
                   fmt::format("{} must be an array of numbers, got {}", what, DescribeNode(node)));
        return std::nullopt;
    }
    std::vector<double> values;
    for (size_t i = 0; i < array->size(); ++i) {
        const toml::node& element = *array->get(i);
        double value = 0.0;
        if (const auto* n = element.as_integer()) {
            value = static_cast<double>(n->get());
        } else if (const auto* f = element.as_floating_point()) {
            value = f->get();
        } else {
            sink.Error(loc, fmt::format("{} element {} must be a number, got {}", what, i + 1,
                                        DescribeNode(element)));
            return std::nullopt;
        }
        if (!std::isfinite(value)) {
            sink.Error(loc, fmt::format("{} element {} must be finite, got {}", what, i + 1,
                                        FormatNumber(value)));
            return std::nullopt;
        }
        values.push_back(value);
    }
    return values;
}

std::optional<std::vector<double>> TableReader::Numbers(std::string_view key) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    return NumbersOf(*node, KeyLoc(key), fmt::format("{}: \"{}\"", context_, key), sink_);
}

std::optional<glm::dvec3> TableReader::Vec3(std::string_view key) {
    std::optional<std::vector<double>> values = Numbers(key);
    if (!values) return std::nullopt;
    if (values->size() != 3) {
        Error(key,
              fmt::format("\"{}\" must have 3 numbers [x, y, z], got {}", key, values->size()));
        return std::nullopt;
    }
    return glm::dvec3((*values)[0], (*values)[1], (*values)[2]);
}

std::optional<double> TableReader::NumberIn(std::string_view key, std::optional<double> lo,
                                            std::optional<double> hi, bool lo_open) {
    std::optional<double> value = Number(key);
    if (!value) return std::nullopt;
    const bool below = lo && (lo_open ? *value <= *lo : *value < *lo);
    const bool above = hi && *value > *hi;
    if (!below && !above) return value;
    std::string expected;
    if (lo && hi)
        expected =
            fmt::format("in {}{}, {}]", lo_open ? "(" : "[", FormatNumber(*lo), FormatNumber(*hi));
    else if (lo)
        expected = lo_open ? fmt::format("greater than {}", FormatNumber(*lo))
                           : fmt::format("at least {}", FormatNumber(*lo));
    else
        expected = fmt::format("at most {}", FormatNumber(*hi));
    Error(key, fmt::format("\"{}\" must be {}, got {}", key, expected, FormatNumber(*value)));
    return std::nullopt;
}

std::optional<int64_t> TableReader::IntegerIn(std::string_view key, std::optional<int64_t> lo,
                                              std::optional<int64_t> hi) {
    std::optional<int64_t> value = Integer(key);
    if (!value) return std::nullopt;
    if ((lo && *value < *lo) || (hi && *value > *hi)) {
        std::string expected = lo && hi ? fmt::format("in [{}, {}]", *lo, *hi)
                               : lo     ? fmt::format("at least {}", *lo)
                                        : fmt::format("at most {}", *hi);
        Error(key, fmt::format("\"{}\" must be {}, got {}", key, expected, *value));
        return std::nullopt;
    }
    return value;
}

void TableReader::ReportBadEnum(std::string_view key, std::string_view value,
                                std::span<const std::string_view> candidates) {
    std::string list;
    for (std::string_view c : candidates)
        list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", c);
    Error(key, fmt::format("\"{}\" must be one of {}, got \"{}\"{}", key, list, value,
                           DidYouMean(value, candidates)));
}

}  // namespace smear::scene
