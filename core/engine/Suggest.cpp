#include "core/engine/Suggest.h"

#include <algorithm>

namespace rf {

size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates,
                         size_t floor) {
    std::string best;
    size_t bestDistance = std::max<size_t>(floor, word.size() / 3) + 1;
    for (auto& c : candidates) {
        size_t d = editDistance(word, c);
        if (d < bestDistance && d < word.size()) { // not every name for a one-letter word
            bestDistance = d;
            best = c;
        }
    }
    return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       size_t floor) {
    std::string best = closestMatch(word, candidates, floor);
    return best.empty() ? "" : " (did you mean \"" + best + "\"?)";
}

} // namespace rf
