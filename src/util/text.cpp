#include "util/text.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace smear {

int EditDistance(std::string_view a, std::string_view b) {
    std::vector<int> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
        int diagonal = row[0];
        row[0] = static_cast<int>(i);
        for (size_t j = 1; j <= b.size(); ++j) {
            int above = row[j];
            int substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
            row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::optional<std::string> ClosestMatch(std::string_view word,
                                        std::span<const std::string_view> candidates) {
    int best = -1;
    std::string_view best_word;
    for (std::string_view c : candidates) {
        int d = EditDistance(word, c);
        if (best < 0 || d < best) {
            best = d;
            best_word = c;
        }
    }
    int allowed = std::max<int>(1, static_cast<int>(word.size()) / 3);
    if (best < 0 || best > allowed) return std::nullopt;
    return std::string(best_word);
}

std::string DidYouMean(std::string_view word, std::span<const std::string_view> candidates) {
    if (auto match = ClosestMatch(word, candidates))
        return fmt::format(" (did you mean \"{}\"?)", *match);
    return {};
}

}  // namespace smear
