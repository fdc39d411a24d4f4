#pragma once
// RunResult as bytes, for MPI workers sending their runs to rank 0. Exact: every double travels as
// its 8 bytes (NaN and the sign of zero included), so rank 0 records what a thread would have
// recorded, bit for bit. Not a storage format (the database is): both ends are the same build.
// Why not JSON: it cannot carry NaN, which the rows use for "undefined".
#include <string>

#include "campaigns/campaign_results.h"

namespace railcosim::campaigns {

std::string encode(const RunResult& result);
// Throws std::runtime_error on bytes that are not an encoded RunResult (truncated, trailing data).
RunResult decode_run_result(const std::string& bytes);

}  // namespace railcosim::campaigns
