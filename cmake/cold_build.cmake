# What makes a cold build (a new machine, CI, scripts/ci-hardening.sh's two clang builds) cheap.
# Most of it goes into the same third-party headers in every file (nlohmann/json, Eigen,
# cpp-httplib, GoogleTest) and into instantiating the same templates from them:
#  - MCB_PCH: those headers are parsed once into a precompiled header instead of once per
#    source file (gcc 12, Release, the 31 files of mcb_planar: 138 CPU s without, 85 s with),
#    and the targets that compile with the same flags and see the same headers share one
#    (REUSE_FROM): building one costs 9-13 CPU s and is 140-200 MB, and 37 targets had one each
#    (about 450 of a cold Release build's 1,000 CPU s); now there is one per kind of target
#    (engine libraries, programs, tests, service tests...), owned by a small target
#    mcb_pch_<n> of its own, so that no target waits for another's whole build;
#  - MCB_UNITY: each target's sources are compiled eight at a time as one translation unit
#    (CMake's unity build), so the templates they share are instantiated and optimised once per
#    eight files (gcc 12, Release, the 12 files of mcb_runner: 74 CPU s one by one, 46 s in two
#    unity files, precompiled header built already). File-local names (anonymous namespaces)
#    therefore have to be unique within a target; ctest and the layer check see the same code.
# Both on by default, off when ccache is the compiler launcher: ccache caches PCH users only
# with extra sloppiness settings, a unity file misses the cache whenever any of its eight files
# changes, so a developer's incremental and cross-worktree hits are worth more there; and that
# build still compiles every file alone, so a file that forgets an #include fails there.
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(mcb_cold_default OFF)
else()
  set(mcb_cold_default ON)
endif()
option(MCB_PCH "Precompile the heavy third-party headers once per kind of target" ${mcb_cold_default})
option(MCB_UNITY "Compile each target's sources in unity batches of eight" ${mcb_cold_default})

# Gives target T the precompiled header of HEADERS shared by every target of its kind: the same
# headers, compile options (warnings, -Werror, the engine's floating-point flags) and position
# independence; a precompiled header is valid only under the flags it was built with. The
# owner, mcb_pch_<n>, compiles one empty file with the first such target's options, include
# paths and definitions (its libraries' too, e.g. cpp-httplib's CPPHTTPLIB_*_SUPPORT) but for
# the project's own: MCB_SOURCE_DIR and the like are in no precompiled header (GCC requires
# only that the macros the header uses agree, clang that none defined in both differ). A header
# that cannot be used is -Winvalid-pch, an error under MCB_WERROR (CI), so a mismatch fails the
# build instead of slowing it silently.
# With REUSE_ONLY, T takes an existing kind's header or none (a single-file target: building a
# header of its own would cost what it saves).
function(mcb_share_precompiled_header t headers)
  cmake_parse_arguments(ARG "REUSE_ONLY" "" "" ${ARGN})
  get_target_property(options ${t} COMPILE_OPTIONS)
  get_target_property(pic ${t} POSITION_INDEPENDENT_CODE)
  string(SHA1 kind "${headers}|${options}|${pic}")
  get_property(owner GLOBAL PROPERTY mcb_pch_owner_${kind})
  if(NOT owner AND ARG_REUSE_ONLY)
    return()
  endif()
  if(NOT owner)
    get_property(count GLOBAL PROPERTY mcb_pch_count)  # (not "n": if(NOT n) tests the constant N)
    if(NOT count)
      set(count 0)
    endif()
    math(EXPR count "${count} + 1")
    set_property(GLOBAL PROPERTY mcb_pch_count ${count})
    set(owner mcb_pch_${count})
    set(source ${PROJECT_BINARY_DIR}/pch/${owner}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "// The precompiled header shared with ${t} and the targets like it (cmake/cold_build.cmake).\n")
    add_library(${owner} STATIC ${source})
    # Exactly what T compiles with, its libraries' usage requirements included, but for the
    # project's own MCB_* definitions; set, not added to, so that nothing of this directory's
    # own options comes in (the hardening builds' -fsanitize=fuzzer-no-link is on the engine and
    # the server, not on the tests); include paths as system ones (the header holds only
    # third-party headers, which T sees as system headers too: no warnings from them).
    set_target_properties(${owner} PROPERTIES
      COMPILE_OPTIONS "$<TARGET_PROPERTY:${t},COMPILE_OPTIONS>"
      COMPILE_DEFINITIONS "$<FILTER:$<TARGET_PROPERTY:${t},COMPILE_DEFINITIONS>,EXCLUDE,^MCB_>"
      INCLUDE_DIRECTORIES "")
    target_include_directories(${owner} SYSTEM PRIVATE $<TARGET_PROPERTY:${t},INCLUDE_DIRECTORIES>)
    if(pic)
      set_target_properties(${owner} PROPERTIES POSITION_INDEPENDENT_CODE ${pic})
    endif()
    target_precompile_headers(${owner} PRIVATE ${headers})
    set_property(GLOBAL PROPERTY mcb_pch_owner_${kind} ${owner})
  endif()
  target_precompile_headers(${t} REUSE_FROM ${owner})
endfunction()

# Every C++ library and executable of the project under `dir` (and its subdirectories) with at
# least two source files gets a precompiled header of the standard and third-party headers it
# can see: Eigen and nlohmann/json everywhere, cpp-httplib where the target links it (through
# mcb_server), GoogleTest in the tests; and is unity-built. One with a single file is listed for
# mcb_cold_build. Plugins (MODULE libraries, built as a user builds them) and targets with C
# sources are left alone.
function(mcb_cold_build_under dir)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    mcb_cold_build_under(${sub})
  endforeach()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(sources ${t} SOURCES)
    set(c_sources ${sources})
    list(FILTER sources INCLUDE REGEX "\\.cpp$")
    list(FILTER c_sources INCLUDE REGEX "\\.c$")
    list(LENGTH sources n)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE)$" OR NOT t MATCHES "^(mcb_|mcbench$)" OR n LESS 1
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
    if(n EQUAL 1)
      # One file: nothing to unity-build; it shares a header its kind already has, once every
      # target with several files has made theirs (mcb_cold_build).
      set_property(TARGET ${t} PROPERTY MCB_PCH_HEADERS "${headers}")
      set_property(GLOBAL APPEND PROPERTY mcb_single_file_targets ${t})
      continue()
    endif()
    if(MCB_PCH)
      mcb_share_precompiled_header(${t} "${headers}")
    endif()
    if(MCB_UNITY)
      set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
      # A file that replaces the global operator new or malloc (the allocation-counting tests)
      # is compiled alone: in a unity file GCC inlines the other files' allocations into its
      # malloc/free pair and reports them as mismatched (-Wmismatched-new-delete).
      get_target_property(dir ${t} SOURCE_DIR)
      foreach(src IN LISTS sources)
        cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY ${dir} OUTPUT_VARIABLE path)
        file(STRINGS ${path} replaces_new REGEX "^(void\\* operator new|extern \"C\" void\\* malloc)\\(")
        if(replaces_new)
          set_source_files_properties(${path} TARGET_DIRECTORY ${t} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
        endif()
      endforeach()
      if(NOT MCB_PCH)
        # The precompiled header puts Eigen first; without it a unity file could see
        # cpp-httplib's <resolv.h> (it defines _res, a parameter name in Eigen) before Eigen.
        set_target_properties(${t} PROPERTIES UNITY_BUILD_CODE_BEFORE_INCLUDE "#include <Eigen/Core>")
      endif()
    endif()
  endforeach()
endfunction()

function(mcb_cold_build)
  mcb_cold_build_under(${PROJECT_SOURCE_DIR})
  if(MCB_PCH)
    get_property(singles GLOBAL PROPERTY mcb_single_file_targets)
    foreach(t IN LISTS singles)
      get_target_property(headers ${t} MCB_PCH_HEADERS)
      mcb_share_precompiled_header(${t} "${headers}" REUSE_ONLY)
    endforeach()
  endif()
endfunction()

mcb_cold_build()
