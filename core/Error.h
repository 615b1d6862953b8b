// Errors and diagnostics: bad input (exit 2) versus failure while running (exit 1).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rf {

/// Where something was written: a file and a 1-based line:column (0 when unknown).
struct SourceLoc {
    std::string file;
    int line = 0;
    int col = 0;
    std::string str() const;
};

/// One problem, printed as `FILE:LINE:COL: error: MESSAGE`.
struct Diagnostic {
    SourceLoc loc;
    std::string message;
    std::string str() const;
};

/// The user's input is wrong: graph, params, mesh file, command line. Exit code 2.
class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message);
    explicit InputError(std::vector<Diagnostic> diagnostics);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

/// Something failed while the graph ran (not the user's input). Exit code 1.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A file could not be written in full (disk full, quota, file size limit, permissions): a
/// RunError that no caller reports as one variant's failure; the whole command stops, and
/// nothing claims to have been written.
class WriteError : public RunError {
public:
    using RunError::RunError;
};

} // namespace rf
