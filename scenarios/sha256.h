#pragma once
// SHA-256 (FIPS 180-4, computed by OpenSSL) of a byte string, as 64 lowercase hex digits. Used for scenario_sha256 in
// summary.json: a run names exactly the scenario text it came from.
#include <string>
#include <string_view>

namespace railcosim::scenarios {

std::string sha256_hex(std::string_view data);

}  // namespace railcosim::scenarios
