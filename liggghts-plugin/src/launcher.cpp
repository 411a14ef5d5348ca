// SPDX-License-Identifier: GPL-3.0-or-later
// sorter-liggghts: Debian's LIGGGHTS with the sorter's fix styles. It takes liggghts' options
// (-in, -var, -log, -echo, -screen, ...) and runs the input script the same way, except that -h
// lists our styles among the native fix styles, --help prints the same and exits with 0, and
// `-screen none` sends the screen output to the null device (see screen_none_to_null_device).
//
// Registration. LIGGGHTS fills its fix style table (the private Modify::fix_map) in Modify's
// constructor, and `clear` replaces Modify by a new one. Both happen in LAMMPS::post_create's
// callers: the LAMMPS constructor and Input::clear call LAMMPS::create() then post_create(), the
// library through its procedure linkage table. This executable defines LAMMPS::post_create, which
// the dynamic linker therefore binds in place of the library's (ELF symbol interposition; the
// symbol is exported by the link option in CMakeLists.txt). Ours calls the library's original and
// then registers the sorter styles in the new Modify, so they survive `clear`. Should a library
// bind post_create internally, main() notices that the hook never ran, registers the styles once
// and warns that `clear` would remove them.
//
// Error exits. LIGGGHTS stops a run on an error without deleting its fixes: Error::all and its
// variants call MPI_Finalize and exit, Error::one calls MPI_Abort. This executable defines both MPI
// functions (the MPI profiling interface: the library's own are PMPI_Finalize and PMPI_Abort), so
// that the record fixes still write the rows they hold (record_keepers.h). They are exported like
// post_create, so LIGGGHTS' calls come here too.
#include "help_text.h"
#include "liggghts_version.h"
#include "record_keepers.h"
#include "sorter_styles.h"

#include "error.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "universe.h"

#include <dlfcn.h>
#include <mpi.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

constexpr const char *kPostCreateSymbol = "_ZN9LAMMPS_NS6LAMMPS11post_createEv";

// Non-virtual member functions take `this` as their first argument (Itanium C++ ABI), so the
// library's LAMMPS::post_create can be called through this pointer type.
using PostCreateFunction = void (*)(LAMMPS *);

PostCreateFunction library_post_create() {
  static const auto function = reinterpret_cast<PostCreateFunction>(dlsym(RTLD_NEXT, kPostCreateSymbol));
  return function;
}

int hook_calls = 0;  // how often LIGGGHTS called our post_create

// LAMMPS::help is private; the explicit-instantiation access idiom (as for Modify::fix_map in
// sorter_styles.cpp) yields its member pointer.
using HelpMember = void (LAMMPS::*)();
HelpMember help_member();
template <HelpMember Member>
struct HelpAccess {
  friend HelpMember help_member() { return Member; }
};
template struct HelpAccess<&LAMMPS::help>;

bool is_help_option(const char *arg) { return std::strcmp(arg, "-h") == 0 || std::strcmp(arg, "-help") == 0; }
bool is_screen_option(const char *arg) { return std::strcmp(arg, "-screen") == 0 || std::strcmp(arg, "-sc") == 0; }
bool is_partition_option(const char *arg) { return std::strcmp(arg, "-partition") == 0 || std::strcmp(arg, "-p") == 0; }

// LIGGGHTS 3.8 writes to its screen in places without checking that it has one: after
// `-screen none` (screen = NULL) fix insert/pack dies with SIGSEGV in Region::reset_random, which
// prints an INFO line to it. The null device discards the screen output just as well. Not with
// -partition: there LIGGGHTS opens one screen file per partition, named by appending its number.
void screen_none_to_null_device(std::vector<char *> &args) {
  static char null_device[] = "/dev/null";
  for (const char *arg : args)
    if (is_partition_option(arg)) return;
  for (std::size_t i = 1; i + 1 < args.size(); ++i)
    if (is_screen_option(args[i]) && std::strcmp(args[i + 1], "none") == 0) args[i + 1] = null_device;
}

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

// Before anything touches the library's classes: is the libliggghts the loader chose the version we
// were compiled for? (The name of Debian's library file carries its version.)
std::string loaded_library_problem() {
  Dl_info info{};
  const auto original = library_post_create();
  if (!original || !dladdr(reinterpret_cast<void *>(original), &info) || !info.dli_fname)
    return "sorter-liggghts: cannot find LIGGGHTS' LAMMPS::post_create in the loaded libliggghts; "
           "is the library a LIGGGHTS " SORTER_LIGGGHTS_VERSION " library?";
  char real[PATH_MAX];
  const std::string path = realpath(info.dli_fname, real) ? real : info.dli_fname;
  const std::string found = LAMMPS_NS::library_file_version(path);
  if (found.empty()) return "";  // unversioned file name: the version text decides (post_create)
  return LAMMPS_NS::version_mismatch_message(found, SORTER_LIGGGHTS_VERSION, path);
}

// Prints LIGGGHTS' help with our styles among the fix styles (rank 0, to the screen like liggghts).
void print_help(LAMMPS &lmp) {
  if (lmp.universe->me != 0 || !lmp.screen) return;
  char *buffer = nullptr;
  std::size_t size = 0;
  FILE *capture = open_memstream(&buffer, &size);
  if (!capture) lmp.error->one(FLERR, "sorter-liggghts: cannot capture LIGGGHTS' help text");
  FILE *screen = lmp.screen;
  lmp.screen = capture;
  (lmp.*help_member())();
  lmp.screen = screen;
  std::fclose(capture);
  const std::string native(buffer, size);
  std::free(buffer);
  try {
    std::fputs(LAMMPS_NS::add_fix_styles_to_help(native, LAMMPS_NS::sorter_fix_styles()).c_str(), screen);
  } catch (const std::runtime_error &e) {
    std::fputs(native.c_str(), screen);
    std::fprintf(screen, "\n* Fix styles of sorter-liggghts (%s)\n\n", e.what());
    for (const auto &style : LAMMPS_NS::sorter_fix_styles()) std::fprintf(screen, "%s\n", style.c_str());
  }
}

}  // namespace

// Called by LIGGGHTS whenever it has created a new Modify (start-up and `clear`), see above.
void LAMMPS::post_create() {
  const auto original = library_post_create();
  if (!original) error->all(FLERR, "sorter-liggghts: cannot find LIGGGHTS' LAMMPS::post_create");
  original(this);
  if (hook_calls++ == 0) {
    const std::string message = LAMMPS_NS::version_mismatch_message(
        LAMMPS_NS::version_text_version(universe->version), SORTER_LIGGGHTS_VERSION,
        std::string("its version text: ") + universe->version);
    if (!message.empty()) error->all(FLERR, message.c_str());
  }
  LAMMPS_NS::register_sorter_styles(*modify);
}

// Error::all and its variants: every rank comes here, so the fixes may gather their rows.
extern "C" int MPI_Finalize() {
  LAMMPS_NS::write_held_records(true);
  return PMPI_Finalize();
}

// Error::one: this rank alone. On one rank that is the whole run; on several, nothing may wait
// for the others, which the abort is about to kill.
extern "C" int MPI_Abort(MPI_Comm comm, int errorcode) {
  int ranks = 1;
  PMPI_Comm_size(MPI_COMM_WORLD, &ranks);
  LAMMPS_NS::write_held_records(ranks == 1);
  std::fflush(nullptr);  // Error::one's message may still sit in the screen's buffer, which an abort drops
  return PMPI_Abort(comm, errorcode);
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);

  const std::string problem = loaded_library_problem();
  if (!problem.empty()) {
    if (world_rank() == 0) std::fprintf(stderr, "ERROR: %s\n", problem.c_str());
    MPI_Finalize();
    return 1;
  }

  // -h makes LIGGGHTS print its help and exit inside the constructor, before our styles are
  // registered: take it out and print the help here. -h and -help end as in liggghts (exit status
  // 1, log.liggghts written); --help, which liggghts rejects, as the project's scripts: status 0,
  // no log file (and it decides when both are given).
  enum class Help { none, liggghts, project } help = Help::none;
  std::vector<char *> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0) {
      help = Help::project;
    } else if (is_help_option(argv[i])) {
      if (help == Help::none) help = Help::liggghts;
    } else {
      args.push_back(argv[i]);
    }
  }
  screen_none_to_null_device(args);
  static char log_option[] = "-log", no_log[] = "none";
  if (help == Help::project) args.insert(args.end(), {log_option, no_log});
  args.push_back(nullptr);

  auto *lmp = new LAMMPS(static_cast<int>(args.size()) - 1, args.data(), MPI_COMM_WORLD);
  if (hook_calls == 0) {
    // The library did not call our post_create: register once; `clear` would lose the styles.
    LAMMPS_NS::register_sorter_styles(*lmp->modify);
    if (lmp->universe->me == 0 && lmp->screen)
      std::fprintf(lmp->screen, "WARNING: sorter-liggghts could not hook LIGGGHTS' post_create: "
                                "the sorter fix styles are gone after a `clear` command\n");
  }

  if (help != Help::none) {
    print_help(*lmp);
    if (help == Help::liggghts) lmp->error->done();  // as liggghts -h: closes the log, finalizes MPI, exits with 1
    delete lmp;
    MPI_Finalize();
    return 0;
  }

  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
