// The names of an enum's values, declared once beside the enum: the node declaration (its
// choice list), the parser of the param and the docs all read them from here.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rf {

/// Specialised beside each enum a param chooses from:
///   template <> struct ChoiceNames<Precision> {
///       static constexpr std::array<std::pair<Precision, std::string_view>, 2> values{
///           {{Precision::Float32, "float32"}, {Precision::Float64, "float64"}}};
///   };
template <class E> struct ChoiceNames;

/// Every name, in declaration order.
template <class E> std::vector<std::string> choiceNames() {
    std::vector<std::string> names;
    for (auto& [value, name] : ChoiceNames<E>::values)
        names.emplace_back(name);
    return names;
}

template <class E> std::string choiceName(E value) {
    for (auto& [v, name] : ChoiceNames<E>::values)
        if (v == value)
            return std::string(name);
    return "?";
}

template <class E> std::optional<E> choiceFromName(std::string_view text) {
    for (auto& [value, name] : ChoiceNames<E>::values)
        if (name == text)
            return value;
    return std::nullopt;
}

} // namespace rf
