// Helpers shared by the batch files (batch_jobs, batch_report, batch_runner,
// batch_merge); not part of the app's interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace apfsim::app::batch_detail {

constexpr std::uint64_t kMaxSeed = std::uint64_t{1} << 53;  // the loader's limit
constexpr size_t kMaxJobs = 10000000;

// Digits only (no sign, no spaces), at most 19 of them, so the value fits.
bool parse_u64(const std::string& s, std::uint64_t* v);

}  // namespace apfsim::app::batch_detail
