#include "base/errors.hpp"

#include <cstdio>
#include <string>

namespace icepd {

namespace {
struct Recorded {
  bool have = false;
  std::string msg, func, file;
  int line = 0;
  PetscErrorCode code = 0;
} g_err;

PetscErrorCode record(MPI_Comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p,
                      const char *mess, void *) {
  if (p == PETSC_ERROR_INITIAL && !g_err.have) {
    g_err.have = true;
    g_err.msg = mess ? mess : "";
    g_err.func = func ? func : "";
    g_err.file = file ? file : "";
    g_err.line = line;
    g_err.code = n;
  }
  return n;
}
} // namespace

PetscErrorCode push_error_handler() {
  return PetscPushErrorHandler(record, nullptr);
}

std::string recorded_error() {
  std::string m = g_err.have ? g_err.msg : "unknown failure";
  while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
    m.pop_back();
  return m;
}

void forget_error() {
  g_err = Recorded();
}

int report_error(MPI_Comm comm, PetscErrorCode ierr) {
  int rank = 0;
  if (!ierr)
    return 0;
  MPI_Comm_rank(comm, &rank);
  // Internal failures keep where they happened; everything else is about the input or the run.
  const PetscErrorCode c = g_err.code;
  const bool internal = c == PETSC_ERR_MEM || c == PETSC_ERR_SIG || c == PETSC_ERR_PLIB || c == PETSC_ERR_LIB ||
                        c == PETSC_ERR_MEMC || c == PETSC_ERR_FP || c == PETSC_ERR_COR || c == PETSC_ERR_POINTER ||
                        c == PETSC_ERR_MPI || c == PETSC_ERR_SUP || c == PETSC_ERR_ORDER || c == PETSC_ERR_INT_OVERFLOW;
  const bool user = !internal;
  if (rank == 0 || !user) {
    std::string m = g_err.have ? g_err.msg : "unknown failure";
    while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
      m.pop_back();
    if (user || !g_err.have)
      std::fprintf(stderr, "icepd: error: %s\n", m.c_str());
    else
      std::fprintf(stderr, "icepd: error: %s [PETSc error %d in %s() at %s:%d]\n", m.c_str(), (int)g_err.code, g_err.func.c_str(),
                   g_err.file.c_str(), g_err.line);
    std::fflush(stderr);
  }
  return ierr ? 1 : 0;
}

} // namespace icepd
