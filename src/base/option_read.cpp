#include "base/option_read.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace icepd {

static bool parses(const char *tok, OptKind k) {
  char *end = nullptr;
  if (k == OptKind::integer)
    std::strtol(tok, &end, 10);
  else
    std::strtod(tok, &end);
  return end != tok && *end == 0;
}

PetscErrorCode check_option_value(MPI_Comm comm, const char *name, const char *help, OptKind k) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool has;
  PetscFunctionBeginUser;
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
  PetscCheck(buf[0], comm, PETSC_ERR_USER_INPUT, "%s: missing value; expected %s (%s)", name,
             k == OptKind::real_list ? "comma-separated numbers" : "a number", help);
  std::string v = buf;
  std::stringstream ss(v);
  std::string tok;
  while (std::getline(ss, tok, k == OptKind::real_list ? ',' : '\0'))
    PetscCheck(parses(tok.c_str(), k), comm, PETSC_ERR_USER_INPUT, "%s %s: '%s' is not %s (%s)", name, buf, tok.c_str(),
               k == OptKind::integer ? "a whole number" : "a number", help);
  PetscFunctionReturn(0);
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
  PetscCall(check_option_value(comm, name, help, OptKind::real_list));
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
  PetscCall(check_option_value(comm, name, help, OptKind::real_list));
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
    if (argv[k][0] == '-' && std::isalpha((unsigned char)argv[k][1]))
      g_command_line.push_back(argv[k]);
}

bool on_command_line(const char *name) {
  return std::find(g_command_line.begin(), g_command_line.end(), std::string(name)) != g_command_line.end();
}

} // namespace icepd
