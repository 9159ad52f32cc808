// The p-quantile of a sample (nearest rank), 0 for none: for latency reports.
#pragma once

#include <algorithm>
#include <vector>

namespace bolyai {

inline double percentile(std::vector<double> values, double p) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    return values[std::min(values.size() - 1, std::size_t(p * double(values.size())))];
}

}  // namespace bolyai
