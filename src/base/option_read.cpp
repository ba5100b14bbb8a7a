#include "base/option_read.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

namespace icepd {

static std::set<std::string> g_known; // option names IcePD asked about

bool help_listing() {
  static int cached = -1;
  if (cached < 0) {
    PetscBool h = PETSC_FALSE;
    if (PetscOptionsHasName(NULL, NULL, "-help", &h)) h = PETSC_FALSE;
    cached = h ? 1 : 0;
  }
  return cached == 1;
}

void note_option(const char *name) {
  g_known.insert(name);
}

// "" when tok is a number of kind k, else what it is not.
static std::string not_a(const std::string &tok, OptKind k) {
  if (tok.find_first_of("xX") != std::string::npos)
    return "a decimal number (no hexadecimal)";
  char *end = nullptr;
  errno = 0;
  if (k == OptKind::integer) {
    const long long v = std::strtoll(tok.c_str(), &end, 10);
    if (end == tok.c_str() || *end)
      return "a whole number";
    if (errno == ERANGE || v > PETSC_MAX_INT || v < PETSC_MIN_INT)
      return "a whole number that fits (|n| < 2^31)";
    return "";
  }
  const double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end)
    return "a number";
  if (!std::isfinite(v))
    return "a finite number";
  return "";
}

PetscErrorCode check_option_value(MPI_Comm comm, const char *name, const char *help, OptKind k, int count, int max_count) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool has;
  PetscFunctionBeginUser;
  note_option(name);
  PetscCall(PetscOptionsGetString(NULL, NULL, name, buf, sizeof(buf), &has));
  if (!has)
    PetscFunctionReturn(0);
  if (k == OptKind::boolean) {
    std::string v = buf;
    for (char &ch : v)
      ch = (char)std::tolower((unsigned char)ch);
    const bool ok =
        v.empty() || v == "1" || v == "0" || v == "true" || v == "false" || v == "yes" || v == "no" || v == "on" || v == "off";
    PetscCheck(ok, comm, PETSC_ERR_USER_INPUT, "%s %s: not a yes/no value; allowed: true, false, 1, 0 (%s)", name, buf, help);
    PetscFunctionReturn(0);
  }
  PetscCheck(k != OptKind::word || buf[0], comm, PETSC_ERR_USER_INPUT,
             "%s: missing value; expected one of the names -help lists for it", name);
  if (k == OptKind::word)
    PetscFunctionReturn(0); // PETSc's enum reader refuses an unknown name, naming the option
  PetscCheck(buf[0], comm, PETSC_ERR_USER_INPUT, "%s: missing value; expected %s (%s)", name,
             k == OptKind::real_list ? "comma-separated numbers" : "a number", help);
  std::string v = buf;
  std::stringstream ss(v);
  std::string tok;
  int n = 0;
  while (std::getline(ss, tok, k == OptKind::real_list ? ',' : '\0')) {
    const std::string what = not_a(tok, k);
    PetscCheck(what.empty(), comm, PETSC_ERR_USER_INPUT, "%s %s: '%s' is not %s (%s)", name, buf, tok.c_str(), what.c_str(),
               help);
    ++n;
  }
  if (k == OptKind::real_list && !v.empty() && v.back() == ',')
    ++n; // a trailing comma is an empty entry
  PetscCheck(count < 0 || n == count, comm, PETSC_ERR_USER_INPUT, "%s %s: expected %d numbers, got %d (%s)", name, buf, count, n,
             help);
  PetscCheck(max_count < 0 || n <= max_count, comm, PETSC_ERR_USER_INPUT, "%s: %d numbers; allowed: at most %d (%s)", name, n,
             max_count, help);
  PetscFunctionReturn(0);
}

static size_t edit_distance(const std::string &a, const std::string &b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j)
    d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] != b[j - 1])});
      prev = cur;
    }
  }
  return d[b.size()];
}

std::string nearest_option(const std::string &name, const std::vector<std::string> &extra) {
  std::string best;
  size_t bd = name.size() / 3 + 1;
  auto consider = [&](const std::string &c) {
    const size_t e = edit_distance(name, c);
    if (e < bd)
      bd = e, best = c;
  };
  for (const std::string &c : g_known)
    consider(c);
  for (const std::string &c : extra)
    consider(c);
  return best;
}

std::string fmt_num(double v) {
  char b[64];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

PetscErrorCode read_box_option(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help, Box &b,
                               PetscBool *set) {
  PetscReal v[6] = {0, 0, 0, 0, 0, 0};
  PetscInt n = 6;
  PetscFunctionBeginUser;
  PetscCall(check_option_value(comm, name, help, OptKind::real_list, 6));
  PetscCall(PetscOptionsRealArray(name, help, NULL, v, &n, set));
  if (!*set)
    PetscFunctionReturn(0);
  PetscCheck(n == 6, comm, PETSC_ERR_USER_INPUT, "%s: expected 6 numbers xmin,ymin,zmin,xmax,ymax,zmax (m), got %d", name,
             (int)n);
  for (int a = 0; a < 3; ++a) {
    PetscCheck(v[a] < v[a + 3], comm, PETSC_ERR_USER_INPUT, "%s: min %g must be below max %g in direction %c", name, (double)v[a],
               (double)v[a + 3], "xyz"[a]);
    b.lo[a] = v[a];
    b.hi[a] = v[a + 3];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode read_vec3_option(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const char *name, const char *help,
                                double out[3], PetscBool *set) {
  PetscReal v[3] = {out[0], out[1], out[2]};
  PetscInt n = 3;
  PetscFunctionBeginUser;
  PetscCall(check_option_value(comm, name, help, OptKind::real_list, 3));
  PetscCall(PetscOptionsRealArray(name, help, NULL, v, &n, set));
  if (*set) {
    PetscCheck(n == 3, comm, PETSC_ERR_USER_INPUT, "%s: expected 3 numbers x,y,z, got %d", name, (int)n);
    for (int a = 0; a < 3; ++a)
      out[a] = v[a];
  }
  PetscFunctionReturn(0);
}

static std::vector<std::string> g_command_line; // option names the user typed

void record_command_line(int argc, char **argv) {
  g_command_line.clear();
  for (int k = 1; k < argc; ++k)
    if (is_option_name(argv[k]))
      g_command_line.push_back(argv[k]);
}

bool on_command_line(const char *name) {
  return std::find(g_command_line.begin(), g_command_line.end(), std::string(name)) != g_command_line.end();
}

PetscErrorCode check_needs(MPI_Comm comm, const char *name, bool main_on, const char *main) {
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, name, &set));
  set = set && on_command_line(name) ? PETSC_TRUE : PETSC_FALSE; // a preset's own refinement, switched off by the user, is not theirs
  PetscCheck(!set || main_on, comm, PETSC_ERR_USER_INPUT, "%s: does nothing without %s; allowed: with %s, or not at all", name, main,
             main);
  PetscFunctionReturn(0);
}

} // namespace icepd
