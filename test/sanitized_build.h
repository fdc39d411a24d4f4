#pragma once
// True in the sanitizer build (CMake preset asan: ASan + UBSan): a run costs ten to forty times
// what it does in Release there, so the slowest tests do less of the same thing in it — shorter
// runs, fewer cases — and the Release suite runs them whole. Tests that use it say what they drop.
namespace railcosim::test {
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
}  // namespace railcosim::test
