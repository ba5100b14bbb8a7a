// Reading options the IcePD way: every value is looked up as text first, so a missing or
// malformed value gets one error that names the option (PETSc's own parser does not say which
// option it was reading); ranges are checked where the option is read, with the allowed range.
// Each component reads its own options with these, inside its own PetscOptionsBegin block.
#pragma once
#include "lattice/lattice.hpp"

#include <petscsys.h>

#include <cctype>

#include <string>
#include <vector>

namespace icepd {

enum class OptKind { real, integer, real_list, boolean, word }; // word: an enum name (must not be empty)

// Error if the option is given with a value that is not of kind k (help: what is expected):
// numbers must parse whole, be finite and not hexadecimal; whole numbers must fit in PetscInt;
// a list must have exactly `count` entries (when >= 0) and at most `max_count` (when >= 0).
// Every name checked here is recorded as a known option (for the unknown-option check).
PetscErrorCode check_option_value(MPI_Comm comm, const char *name, const char *help, OptKind k, int count = -1,
                                  int max_count = -1);
// Record an option read some other way (an enum, a string) as known.
void note_option(const char *name);
// The options IcePD asked about so far, and the one nearest to `name` among them and `extra`
// ("" if none is close: an edit distance above a third of the name's length).
std::string nearest_option(const std::string &name, const std::vector<std::string> &extra);

// %g without PETSc's trailing dot (for messages).
std::string fmt_num(double v);

// xmin,ymin,zmin,xmax,ymax,zmax (m), each min below its max.  *set: given.
PetscErrorCode read_box_option(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help, Box &b,
                               PetscBool *set);
// x,y,z; out keeps its value when the option is absent.
PetscErrorCode read_vec3_option(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help,
                                double out[3], PetscBool *set);

// The command line as the user typed it (option names), recorded before any preset is merged.
void record_command_line(int argc, char **argv);
// An option that only refines another: typed on the command line while the other is off, it would
// do nothing.  Refused naming both (main_on: whether the main option is in effect; main: how to
// turn it on).  A preset's refinement of an option the user turns off is not refused.
PetscErrorCode check_needs(MPI_Comm comm, const char *name, bool main_on, const char *main);
// A word that is an option's name: a dash and a letter (a negative number is a value).
inline bool is_option_name(const char *t) {
  return t[0] == '-' && std::isalpha((unsigned char)t[1]);
}
// Whether the user typed this option (e.g. "-snapshot_times") on the command line, not in a preset.
bool on_command_line(const char *name);

// -help: the options pass lists item 0 of every numbered family whole (each shape's options
// included), with nothing required and nothing checked or loaded, so the manual shows every option.
bool help_listing();

// Up to this many numbered items (-region_N_box, -bc_N_box, -probe_N_box, -body_N_*).
constexpr int kMaxNumbered = 64;

} // namespace icepd

// Inside a PetscOptionsBegin block, with `comm` in scope.
#define ICEPD_OPT_ENUM(name, help, list, v, set)                                                                                 \
  do {                                                                                                                           \
    PetscCall(::icepd::check_option_value(comm, name, help, ::icepd::OptKind::word));                                            \
    PetscCall(PetscOptionsEnum(name, help, NULL, list, (PetscEnum)(v), (PetscEnum *)&(v), set));                                 \
  } while (0)
#define ICEPD_OPT_REAL(name, help, v, set)                                                                                       \
  do {                                                                                                                           \
    PetscCall(::icepd::check_option_value(comm, name, help, ::icepd::OptKind::real));                                            \
    PetscCall(PetscOptionsReal(name, help, NULL, *(v), v, set));                                                                 \
  } while (0)
#define ICEPD_OPT_INT(name, help, v, set)                                                                                        \
  do {                                                                                                                           \
    PetscCall(::icepd::check_option_value(comm, name, help, ::icepd::OptKind::integer));                                         \
    PetscCall(PetscOptionsInt(name, help, NULL, *(v), v, set));                                                                  \
  } while (0)
#define ICEPD_OPT_BOOL(name, help, v, set)                                                                                       \
  do {                                                                                                                           \
    PetscCall(::icepd::check_option_value(comm, name, help, ::icepd::OptKind::boolean));                                         \
    PetscCall(PetscOptionsBool(name, help, NULL, *(v), v, set));                                                                 \
  } while (0)
// The message names the option, the value and what is allowed.
#define ICEPD_CHECK_RANGE(cond, name, val, range)                                                                                \
  PetscCheck(cond, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: %s", name,                                         \
             ::icepd::fmt_num((double)(val)).c_str(), range)
