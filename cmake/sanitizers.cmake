# Hardening builds (README "Hardening"):
#   -DMCB_SANITIZE=address,undefined   every target built and linked with those sanitizers
#   -DMCB_SANITIZE=thread              ThreadSanitizer
#   -DMCB_FUZZ=ON                      (clang) libFuzzer harnesses tests/fuzz/fuzz_<name>; the
#                                      engine and the server are built with
#                                      -fsanitize=fuzzer-no-link so the code the fuzzers drive
#                                      is coverage-instrumented (tests/ is not: tests/CMakeLists.txt)
# Without them the build is unchanged; the fuzz regression replays (tests/fuzz/) are built in
# every build.
set(MCB_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")
option(MCB_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

if(MCB_SANITIZE)
  # Line tables are all a sanitizer's stack trace needs (file:line per frame); full -g costs
  # 14-32% more compile time (three files of engine, server and tests, clang 14, -O1 ASan).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  else()
    add_compile_options(-g1)
  endif()
  add_compile_options(-fsanitize=${MCB_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MCB_SANITIZE})
  if(MCB_SANITIZE MATCHES "undefined")
    # A finding fails the test (exit code) instead of printing and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

if(MCB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MCB_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
