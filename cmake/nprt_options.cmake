# Compile options every nprt target gets: warnings (errors in CI), and sanitizers when asked.
add_library(nprt_options INTERFACE)
target_compile_options(nprt_options INTERFACE -Wall -Wextra -Wpedantic)
if(NPRT_WERROR)
  target_compile_options(nprt_options INTERFACE -Werror)
endif()
if(NPRT_ASSERTIONS)
  target_compile_definitions(nprt_options INTERFACE NPRT_ASSERTIONS=1)
endif()
# Fuzz builds: every target instrumented for libFuzzer's coverage; the harnesses add its main.
set(nprt_sanitizers "${NPRT_SANITIZE}")
if(NPRT_FUZZ)
  list(APPEND nprt_sanitizers fuzzer-no-link)
  list(JOIN nprt_sanitizers "," nprt_sanitizers)
endif()
if(nprt_sanitizers)
  target_compile_options(nprt_options INTERFACE -fsanitize=${nprt_sanitizers} -fno-omit-frame-pointer
                                                -fno-sanitize-recover=all)
  target_link_options(nprt_options INTERFACE -fsanitize=${nprt_sanitizers})
endif()
# Release builds: the rasterizer is written to vectorise on the baseline ISA; -march is left to the
# user (a binary built here must run on CI's machine and on the device machine alike).
