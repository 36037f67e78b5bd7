# libFuzzer harnesses (README.md here): one per mesh reader and one for the scene options. Built
# only with -DNPRT_FUZZ=ON and clang (scripts/fuzz does both), everything instrumented for
# coverage (fuzzer-no-link) with AddressSanitizer and UndefinedBehaviorSanitizer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "NPRT_FUZZ needs clang (libFuzzer): configure with CXX=clang++, or run scripts/fuzz")
endif()

foreach(format off obj ply stl)
  add_executable(fuzz_read_${format} fuzz_read_mesh.cpp)
  target_compile_definitions(fuzz_read_${format} PRIVATE NPRT_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_read_${format} PRIVATE nprt_options nprt_mesh_io)
  target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_scene_options fuzz_scene_options.cpp)
target_link_libraries(fuzz_scene_options PRIVATE nprt_options nprt_scene_args)
target_link_options(fuzz_scene_options PRIVATE -fsanitize=fuzzer)

# The surfaces beside the readers: the batch manifest, the viewer's replay format, the sidecar.
add_executable(fuzz_manifest fuzz_manifest.cpp)
target_link_libraries(fuzz_manifest PRIVATE nprt_options nprt_manifest)
add_executable(fuzz_replay fuzz_replay.cpp)
target_link_libraries(fuzz_replay PRIVATE nprt_options nprt_viewer_input)
add_executable(fuzz_sidecar fuzz_sidecar.cpp)
target_link_libraries(fuzz_sidecar PRIVATE nprt_options nprt_mesh_io)
foreach(h manifest replay sidecar)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()

add_custom_target(nprt_fuzzers DEPENDS fuzz_read_off fuzz_read_obj fuzz_read_ply fuzz_read_stl fuzz_scene_options
                                       fuzz_manifest fuzz_replay fuzz_sidecar)

# CI's short runs (ctest -L fuzz in build-fuzz): each harness for NPRT_FUZZ_SECONDS from the
# committed seeds (read only: new inputs go to the scratch corpus, the first folder). A finding
# fails the test and leaves its input as build-fuzz/findings/<harness>-crash-*.
set(NPRT_FUZZ_SECONDS 20 CACHE STRING "Seconds per harness in ctest's short fuzz runs")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/findings)
foreach(h off obj ply stl options manifest replay sidecar)
  set(exe fuzz_read_${h})
  if(h STREQUAL "options")
    set(exe fuzz_scene_options)
  elseif(h MATCHES "^(manifest|replay|sidecar)$")
    set(exe fuzz_${h})
  endif()
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/corpus/${h})
  add_test(NAME "fuzz: ${exe}, ${NPRT_FUZZ_SECONDS} s from the seed corpus, no findings"
           COMMAND ${exe} -max_total_time=${NPRT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=1024 -malloc_limit_mb=512
                   -max_len=8192 -dict=${CMAKE_CURRENT_SOURCE_DIR}/${h}.dict
                   -artifact_prefix=${PROJECT_BINARY_DIR}/findings/${exe}- ${PROJECT_BINARY_DIR}/corpus/${h}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set_tests_properties("fuzz: ${exe}, ${NPRT_FUZZ_SECONDS} s from the seed corpus, no findings" PROPERTIES
                       LABELS "reliability;fuzz" TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:allocator_release_to_os_interval_ms=-1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
