// Counts for the stress suites (tests named Stress*): `make test` runs them bounded, in seconds;
// `make stress` sets BOLYAI_STRESS=long and runs the same code with the long counts.
#pragma once

#include <cstdlib>
#include <string_view>

namespace bolyai {

inline bool long_stress() {
    const char* mode = std::getenv("BOLYAI_STRESS");
    return mode && std::string_view(mode) == "long";
}

inline long stress_count(long bounded, long long_count) { return long_stress() ? long_count : bounded; }

}  // namespace bolyai
