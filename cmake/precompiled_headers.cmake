# Precompiled headers (-DMCB_PCH=ON; scripts/ci-hardening.sh turns it on for its two clang
# builds). Most of a cold sanitizer build goes into the same third-party headers in every file
# (nlohmann/json, Eigen, cpp-httplib, GoogleTest): with this each target of the project parses
# and instantiates them once, in its own precompiled header, instead of once per source file.
# Off by default: the Release build keeps ccache's cross-worktree hits (ccache caches PCH users
# only with extra sloppiness settings), and a file that forgets an #include still fails there.
option(MCB_PCH "Precompile the heavy third-party headers once per target" OFF)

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
