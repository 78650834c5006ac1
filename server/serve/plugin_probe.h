#pragma once
// Plugin libraries loaded once in a throwaway child process before the caller loads them itself
// (plugin/plugin_library.h), so that a library whose loading crashes (its entry point or a static
// constructor dereferences null, aborts, ...) or never returns is an error naming it, instead of
// killing or hanging `mcbench serve` (and every other command) at start.
//
// The child is fork()ed without exec and calls dlopen and the entry point: call this before the
// process starts any thread (the CLI commands call it first thing, from LoadFilters).
#include <chrono>
#include <filesystem>
#include <string>

namespace mcb::serve {

// "" when loading `library` in a child process returned (whether or not it loaded: an ordinary
// load error is the caller's own load to report, with its message), or the error: "crashed while
// loading (SIGSEGV)", "did not finish loading within 20 s" (the child is killed), or that no
// child could be started.
std::string ProbePluginLibrary(const std::filesystem::path& library,
                               std::chrono::milliseconds timeout = std::chrono::seconds(20));

}  // namespace mcb::serve
