// icepd: bond-based peridynamics (PMB) for ice broken by rigid structures.
// Run `icepd -help` for every option with its unit and default; `icepd -scene NAME` runs a preset.
#include "app/ensemble.hpp"
#include "app/options.hpp"
#include "app/simulation.hpp"
#include "base/errors.hpp"
#include "base/events.hpp"
#include "base/signals.hpp"
#include "integrate/fracture_adapt.hpp"
#include "integrate/pdadr.hpp"
#include "integrate/pdverlet.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

// -help: everything PETSc and IcePD print to stdout during the options pass is gathered here
// (PetscVFPrintf, through which PetscPrintf and PETSc's help printing go), then written with
// IcePD's sections first (print_help); PETSc's own follow with -help_petsc.
static std::string g_help;
static PetscErrorCode (*g_vfprintf)(FILE *, const char[], va_list) = nullptr; // PETSc's own
static PetscErrorCode gather_stdout(FILE *fd, const char format[], va_list ap) {
  if (fd != stdout) return g_vfprintf(fd, format, ap);
  char buf[16384];
  size_t n = 0;
  PetscErrorCode ierr = PetscVSNPrintf(buf, sizeof(buf), format, &n, ap); // PETSc's formats (a real's %g keeps its point)
  if (!ierr) g_help.append(buf, std::min<size_t>(std::strlen(buf), sizeof(buf) - 1));
  return ierr;
}

// The gathered help: the introduction, IcePD's sections, then PETSc's or a line that says how to
// see them.  Sections are separated by PETSc's rule of 40 dashes; the introduction is the first.
static void print_help(bool petsc) {
  const std::string rule = "----------------------------------------\n";
  std::vector<std::string> parts;
  for (size_t at = 0;;) {
    const size_t next = g_help.find(rule, at);
    parts.push_back(g_help.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) break;
    at = next + rule.size();
  }
  std::string out = parts.empty() ? "" : parts[0], rest;
  for (size_t k = 1; k < parts.size(); ++k)
    (parts[k].compare(0, 5, "IcePD") == 0 ? out : rest) += rule + parts[k];
  out += rule;
  if (petsc)
    out += "PETSc's own options, as PETSc lists them:\n" + rest;
  else
    out += "PETSc's own options (the -ts_* integrators, solvers, viewers, logging, -log_view): icepd -help -help_petsc\n";
  std::fputs(out.c_str(), stdout);
  std::fflush(stdout);
}

static const char help[] = "IcePD: bond-based peridynamics for ice broken by rigid structures.\n"
                           "  icepd -scene NAME [options]   (scene presets live in options/NAME.opts)\n"
                           "  icepd [options]               (a scene from the options alone: ice regions and an end time needed)\n"
                           "  icepd -help [-help_petsc]     (this list; with -help_petsc, PETSc's own options after it)\n"
                           "Numbered options are written with 0 below and go on 1, 2, ... with no gaps (docs/options.md).\n\n";

// One run, or with -ensemble_size an ensemble of them (app/ensemble.hpp); *code: the exit status
// when no error is returned.
static PetscErrorCode run(int argc, char **argv, int *code) {
  icepd::Simulation s;
  bool ensemble;
  PetscBool help;
  PetscFunctionBeginUser;
  *code = 0;
  s.args.assign(argv, argv + argc);
  PetscCall(icepd::register_log_events());
  PetscCall(icepd::register_pdverlet());
  PetscCall(icepd::register_pdadr());
  PetscCall(icepd::register_fracture_adapt());
  PetscCall(icepd::load_scene_preset(PETSC_COMM_WORLD, argc, argv, s.opt.scene));
  PetscCall(icepd::ensemble_requested(&ensemble));
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));
  if (ensemble && !help)
    PetscFunctionReturn(icepd::ensemble_run(s.args, s.opt.scene, code));
  if (help)
    PetscCall(icepd::ensemble_help(PETSC_COMM_WORLD));
  PetscErrorCode ierr = icepd::sim_setup(s);
  if (!ierr) ierr = icepd::sim_run(s);
  if (s.interrupted) *code = icepd::kExitInterrupted;
  PetscCall(icepd::sim_destroy(s));
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv) {
  // PETSc reads -options_file (from the command line or PETSC_OPTIONS) inside PetscInitialize and
  // answers a bad file with a traceback, and it ignores a word that is no option's value; check
  // both first so the user gets one line.
  std::string problem = icepd::arguments_problem(std::vector<std::string>(argv + 1, argv + argc), "");
  if (problem.empty())
    if (const char *env = std::getenv("PETSC_OPTIONS")) {
      std::istringstream in(env);
      std::vector<std::string> words;
      for (std::string w; in >> w;)
        words.push_back(w);
      problem = icepd::arguments_problem(words, " in PETSC_OPTIONS");
    }
  if (!problem.empty()) {
    const char *r = std::getenv("OMPI_COMM_WORLD_RANK");
    if (!r || !std::strcmp(r, "0")) std::fprintf(stderr, "icepd: error: %s\n", problem.c_str());
    return 1;
  }
  bool want_help = false, petsc_help = false;
  for (int k = 1; k < argc; ++k) {
    want_help = want_help || !std::strcmp(argv[k], "-help");
    petsc_help = petsc_help || !std::strcmp(argv[k], "-help_petsc");
  }
  g_vfprintf = PetscVFPrintf;
  if (want_help) PetscVFPrintf = gather_stdout; // before PetscInitialize, which prints PETSc's part first
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  icepd::push_error_handler();
  icepd::install_stop_signals(); // after PetscInitialize: they replace PETSc's handlers for these two
  int status = 0;
  ierr = run(argc, argv, &status);
  if (want_help) {
    PetscVFPrintf = g_vfprintf;
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank && !ierr) print_help(petsc_help);
    if (!rank && ierr) std::fputs(g_help.c_str(), stdout); // what was printed before the error, as it came
  }
  const int code = icepd::report_error(PETSC_COMM_WORLD, ierr);
  PetscPopErrorHandler();
  PetscFinalize();
  return code ? code : status;
}
