# Precompiled headers. Most of a cold build goes into the same third-party headers in every file
# (nlohmann/json, Eigen, cpp-httplib, GoogleTest): with this each target of the project parses
# and instantiates them once, in its own precompiled header, instead of once per source file
# (gcc 12, Release, the 31 files of mcb_planar: 138 CPU s without, 85 s with).
# On by default, off when ccache is the compiler launcher: ccache caches PCH users only with
# extra sloppiness settings, so a developer's incremental and cross-worktree hits are worth more
# there, and a file that forgets an #include still fails in that build. A cold build (a new
# machine, CI, scripts/ci-hardening.sh's two clang builds) gets the precompiled headers.
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(mcb_pch_default OFF)
else()
  set(mcb_pch_default ON)
endif()
option(MCB_PCH "Precompile the heavy third-party headers once per target" ${mcb_pch_default})

# Every C++ library and executable of the project under `dir` (and its subdirectories) with at
# least two source files (one file gains nothing) gets a precompiled header of the standard and
# third-party headers it can see: Eigen and nlohmann/json everywhere, cpp-httplib where the
# target links it (through mcb_server), GoogleTest in the tests. Plugins (MODULE libraries, built
# as a user builds them) and targets with C sources are left alone.
function(mcb_precompile_headers_under dir)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    mcb_precompile_headers_under(${sub})
  endforeach()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(sources ${t} SOURCES)
    set(c_sources ${sources})
    list(FILTER sources INCLUDE REGEX "\\.cpp$")
    list(FILTER c_sources INCLUDE REGEX "\\.c$")
    list(LENGTH sources n)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE)$" OR NOT t MATCHES "^(mcb_|mcbench$)" OR n LESS 2
       OR c_sources)
      continue()
    endif()
    get_target_property(libs ${t} LINK_LIBRARIES)
    set(headers <algorithm> <cmath> <filesystem> <functional> <map> <memory> <mutex> <optional>
                <sstream> <string> <thread> <vector> <Eigen/Core> <nlohmann/json.hpp>)
    if(libs MATCHES "mcb_server|PkgConfig::HTTPLIB")
      list(APPEND headers <httplib.h>)
    endif()
    if(libs MATCHES "GTest::")
      list(APPEND headers <gtest/gtest.h>)
    endif()
    target_precompile_headers(${t} PRIVATE ${headers})
  endforeach()
endfunction()

if(MCB_PCH)
  mcb_precompile_headers_under(${PROJECT_SOURCE_DIR})
endif()
