#pragma once
// True in the sanitizer build (CMake preset asan: ASan + UBSan, the libraries at -O1): the tests
// that run simulations take 5-10 times as long there as in Release (40-80 times with the
// libraries at -O0), so the slowest do less of the same thing in it — shorter runs, fewer cases —
// and the Release suite runs them whole. Tests that use it say what they drop.
namespace railcosim::test {
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
}  // namespace railcosim::test
