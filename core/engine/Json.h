// A JSON reader that remembers where every value was written (line:column), which
// nlohmann::json alone does not; also reports duplicate keys instead of overwriting.
#pragma once

#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace rf {

using Json = nlohmann::ordered_json;

/// A parsed document: the value and the position of every value and key, by JSON pointer
/// ("/nodes/clip/params/near"). Keys are recorded under the pointer of their value + "#key".
struct LocatedJson {
    Json value;
    std::string file;
    std::map<std::string, std::pair<int, int>> positions;

    /// Where the value at `pointer` starts; falls back to the nearest parent that is known.
    SourceLoc locOf(const std::string& pointer) const;
    /// Where the key of the member at `pointer` is written.
    SourceLoc keyLocOf(const std::string& pointer) const;
};

/// Escapes a key for use in a JSON pointer ("~" → "~0", "/" → "~1").
std::string jsonPointerEscape(const std::string& key);

/// Parses `text`; syntax errors and duplicate keys throw InputError with FILE:LINE:COL.
LocatedJson parseLocatedJson(const std::string& text, const std::string& file);

/// Reads and parses a file; a missing or unreadable file is an InputError naming it.
LocatedJson readLocatedJson(const std::string& path);

/// A short rendering of a value for messages: numbers, strings, `[3 items]`, `{...}`.
std::string jsonBrief(const Json& value);

} // namespace rf
