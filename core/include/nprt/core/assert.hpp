#pragma once
// Invariants inside hot loops (ARCHITECTURE.md, "Errors"): NPRT_ASSERT(cond) checks cond where
// NPRT_ASSERTIONS is defined (the sanitizer and fuzz builds, and -DNPRT_ASSERTIONS=ON), and is
// compiled out elsewhere (Release builds: no code, cond not evaluated). A failed one is a bug in
// nprt, not bad input, which gets `nprt: error:` and an exception instead.

#if defined(NPRT_ASSERTIONS)
#include <cstdio>
#include <cstdlib>

namespace nprt::detail {
[[noreturn, gnu::cold, gnu::noinline]] inline void assertionFailed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "nprt: internal error: %s:%d: %s does not hold\n", file, line, what);
  std::abort();
}
} // namespace nprt::detail

#define NPRT_ASSERT(cond) ((cond) ? void(0) : ::nprt::detail::assertionFailed(#cond, __FILE__, __LINE__))
#else
#define NPRT_ASSERT(cond) ((void)sizeof((cond) ? 1 : 0))
#endif
