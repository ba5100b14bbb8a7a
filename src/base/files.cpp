#include "base/files.hpp"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace icepd {

PetscErrorCode ensure_output_dir(MPI_Comm comm, const std::string &dir) {
  int rank, ok = 1;
  char why[512] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    std::string p;
    for (size_t k = 0; k <= dir.size() && ok; ++k) {
      if (k == dir.size() || (dir[k] == '/' && k > 0)) {
        p = dir.substr(0, k);
        struct stat st;
        if (stat(p.c_str(), &st) == 0) {
          if (!S_ISDIR(st.st_mode)) {
            ok = 0;
            snprintf(why, sizeof(why), "%s exists and is not a folder", p.c_str());
          }
        } else if (mkdir(p.c_str(), 0775) != 0) {
          ok = 0;
          snprintf(why, sizeof(why), "cannot create %s (%s)", p.c_str(), strerror(errno));
        }
      }
    }
    if (ok && access(dir.c_str(), W_OK | X_OK) != 0) {
      ok = 0;
      snprintf(why, sizeof(why), "%s is not writable (%s)", dir.c_str(), strerror(errno));
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "-output_dir %s: %s; give a writable folder", dir.c_str(), why);
  PetscFunctionReturn(0);
}

PetscErrorCode PartialFile::open(MPI_Comm comm, const std::string &path) {
  int rank;
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    fp_ = std::fopen((path + ".partial").c_str(), "w");
    PetscCheck(fp_, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s.partial (%s)", path.c_str(), strerror(errno));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PartialFile::commit() {
  PetscFunctionBeginUser;
  if (fp_) {
    PetscCheck(std::fclose(fp_) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot finish %s.partial (%s)", path_.c_str(),
               strerror(errno));
    fp_ = nullptr;
    PetscCheck(std::rename((path_ + ".partial").c_str(), path_.c_str()) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE,
               "cannot rename %s.partial (%s)", path_.c_str(), strerror(errno));
  }
  PetscFunctionReturn(0);
}

PartialFile::~PartialFile() {
  if (fp_)
    std::fclose(fp_);
}

} // namespace icepd
