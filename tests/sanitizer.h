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
