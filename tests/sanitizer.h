#pragma once
// EYECATCH_UNDER_ASAN: defined when this test is built with AddressSanitizer (clang's __has_feature, GCC's
// __SANITIZE_ADDRESS__), for the few tests that cannot or need not run there (said where they skip).

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EYECATCH_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) && !defined(EYECATCH_UNDER_ASAN)
#define EYECATCH_UNDER_ASAN 1
#endif

// EYECATCH_SKIP_UNDER_ASAN(why): the rest of this test runs in the optimised builds only, for a test
// whose code the sanitizer build already runs elsewhere (many trials or frames of it cost minutes there).
#ifdef EYECATCH_UNDER_ASAN
#define EYECATCH_SKIP_UNDER_ASAN(why) GTEST_SKIP() << why
#else
#define EYECATCH_SKIP_UNDER_ASAN(why) static_cast<void>(0)
#endif

// The same as a constant, for tests that do less there rather than skip.
#ifdef EYECATCH_UNDER_ASAN
inline constexpr bool kUnderAsan = true;
#else
inline constexpr bool kUnderAsan = false;
#endif
