#include "util/limits.h"

#include <fmt/format.h>

namespace smear {

std::string LimitMessage(std::string_view what, std::int64_t value, std::int64_t limit,
                         std::string_view unit, std::string_view flag) {
    const std::string units = unit.empty() ? std::string() : fmt::format(" {}", unit);
    return fmt::format("{} is {}{}, over the limit of {}{} (raise it with {})", what, value, units,
                       limit, units, flag);
}

void CheckLimit(std::string_view what, std::int64_t value, std::int64_t limit,
                std::string_view unit, std::string_view flag) {
    if (value > limit) throw LimitError(LimitMessage(what, value, limit, unit, flag));
}

}  // namespace smear
