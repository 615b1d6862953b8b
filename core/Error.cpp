#include "core/Error.h"

namespace rf {

std::string SourceLoc::str() const {
    std::string s = file;
    if (line > 0)
        s += ":" + std::to_string(line) + ":" + std::to_string(col);
    return s;
}

std::string Diagnostic::str() const {
    std::string where = loc.str();
    return (where.empty() ? std::string() : where + ": ") + "error: " + message;
}

namespace {
std::string joinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const auto& d : diagnostics) {
        if (!text.empty())
            text += '\n';
        text += d.str();
    }
    return text;
}
} // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

} // namespace rf
