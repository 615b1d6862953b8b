// Tests that need something from outside the build (a Debian package, an X server): on a
// developer's machine a missing one skips the test and says what to install; under CI=true,
// where scripts/install-deps.sh has installed everything, it fails the test.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace rf::test {

inline bool inCi() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

} // namespace rf::test

/// Skips (or, under CI=true, fails) the current test unless `condition` holds.
#define RF_REQUIRE(condition, what)                                                                \
    do {                                                                                           \
        if (!(condition)) {                                                                        \
            if (::rf::test::inCi())                                                                \
                FAIL() << what << " (CI=true: a missing dependency fails the test)";               \
            else                                                                                   \
                GTEST_SKIP() << what;                                                              \
        }                                                                                          \
    } while (0)
