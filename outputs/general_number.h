#pragma once
// std::to_chars(first, last, v, std::chars_format::general, precision) — printf's %.*g — with a
// fast path for the numbers a report's plots are made of: 6 significant digits of pixel
// coordinates and values between 1e-4 and 10^precision (some 50 000 per report, 60 % of the
// report's instructions through libstdc++'s Ryu printf). The fast path scales |v| by a power of
// ten, rounds to an integer of `precision` digits and prints it in fixed notation; whenever that
// could differ from the exact decimal rounding (the scaled value within 4 ulp of a half, a
// rounding up to 10^precision, zero, a value outside the range) it hands over to std::to_chars.
// The bytes are those of std::to_chars (test/outputs/general_number_test.cpp).
#include <charconv>

namespace railcosim::outputs {

// `last - first` must be at least 32 + precision bytes for the fast path (else always
// std::to_chars); precision in [1, 15] takes it.
std::to_chars_result to_chars_general(char* first, char* last, double v, int precision);

}  // namespace railcosim::outputs
