// The gdcbf program comes as two executables in one directory. `gdcbf` runs the exact engine's verbs
// itself and hands every other command line to `gdcbf-all`, which has every verb. The exact engine's
// verbs then start without loading the trainer's shared libraries: HDF5 and MuJoCo with their own
// (curl, GnuTLS, Kerberos, LDAP and some thirty more) took 16 of the 18 ms of each start here, more than
// a tenth of loading and solving a 68 MB PRISM model.
#pragma once

#include <span>
#include <string_view>

namespace gdcbf::app {

// The verbs `gdcbf` runs itself: they need only the exact engine.
inline constexpr std::string_view exact_engine_verbs[] = {"solve", "verify", "audit", "leakage", "render"};

// Whether this command line is one for `gdcbf` itself: its first argument is one of exact_engine_verbs.
bool runs_here(std::span<char*> arguments);

// Replaces this process by gdcbf-all, beside this executable, with the same arguments (argv[0] kept, so
// messages and help still say gdcbf). Returns only when it cannot: then it has printed one line saying
// why, and the result is the exit code.
int run_all_verbs(char** argv);

}  // namespace gdcbf::app
