#include "base/files.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace icepd {

std::string options_dir() {
  const char *env = std::getenv("ICEPD_OPTIONS_DIR");
  return env && *env ? env : ICEPD_OPTIONS_DIR;
}

std::string find_data_file(const std::string &given) {
  struct stat st;
  if (given.empty()) return "";
  if (stat(given.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return given;
  if (given[0] != '/') {
    const std::string p = options_dir() + "/" + given;
    if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return p;
  }
  return "";
}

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
        } else if (mkdir(p.c_str(), 0775) != 0 && !(errno == EEXIST && stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode))) {
          // (another process may make the same folder between the stat and the mkdir: ensemble
          // members side by side make their common parent)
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

PetscErrorCode clear_earlier_output(MPI_Comm comm, const std::string &dir, const std::vector<std::string> &names) {
  int rank, removed = 0, failed = 0;
  char what[256] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0)
    for (const std::string &n : names)
      for (const std::string &f : {dir + "/" + n, dir + "/" + n + ".partial"}) {
        struct stat st;
        if (lstat(f.c_str(), &st) != 0)
          continue;
        if (S_ISREG(st.st_mode) && std::remove(f.c_str()) == 0)
          ++removed;
        else if (!failed++)
          snprintf(what, sizeof(what), "%s (%s)", f.c_str(), S_ISREG(st.st_mode) ? strerror(errno) : "not a file");
      }
  PetscCallMPI(MPI_Bcast(&removed, 1, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(what, sizeof(what), MPI_CHAR, 0, comm));
  PetscCheck(!failed, comm, PETSC_ERR_FILE_OPEN, "-output_dir %s: cannot remove an earlier run's %s; give another folder",
             dir.c_str(), what);
  if (removed)
    PetscCall(PetscPrintf(comm, "IcePD: removed %d file(s) an earlier run left in %s\n", removed, dir.c_str()));
  PetscFunctionReturn(0);
}

// Both are collective: rank 0 writes, every rank learns whether it worked (no rank waits for one
// that has stopped).
PetscErrorCode PartialFile::open(MPI_Comm comm, const std::string &path) {
  int rank, ok = 1;
  char why[256] = "";
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    fp_ = std::fopen((path + ".partial").c_str(), "w");
    if (!fp_)
      ok = 0, snprintf(why, sizeof(why), "%s", strerror(errno));
    else if (resumed_ && (std::fwrite(resume_.data(), 1, resume_.size(), fp_) != resume_.size() || std::fflush(fp_) != 0))
      ok = 0, snprintf(why, sizeof(why), "%s", strerror(errno));
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot write %s.partial (%s)", path.c_str(), why);
  PetscFunctionReturn(0);
}

// A write that failed at any time (a full disk, even for a moment) leaves the stream's error flag
// set: the file then keeps its .partial name and the run fails, naming it.
PetscErrorCode PartialFile::commit() {
  int rank, ok = 1;
  char why[256] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  if (rank == 0 && fp_) {
    FILE *f = fp_;
    fp_ = nullptr; // closed once, whatever happens
    const bool werr = std::fflush(f) != 0 || std::ferror(f);
    const int e1 = errno;
    const bool cerr = std::fclose(f) != 0;
    if (werr || cerr)
      ok = 0, snprintf(why, sizeof(why), "a write failed: %s", strerror(werr ? e1 : errno));
    else if (std::rename((path_ + ".partial").c_str(), path_.c_str()) != 0)
      ok = 0, snprintf(why, sizeof(why), "cannot rename it (%s)", strerror(errno));
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "output %s.partial: %s; it keeps its .partial name", path_.c_str(), why);
  PetscFunctionReturn(0);
}

PetscErrorCode PartialFile::contents(std::string &text) {
  int rank, ok = 1;
  char why[256] = "";
  PetscFunctionBeginUser;
  text.clear();
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  if (rank == 0 && fp_) {
    if (std::fflush(fp_) != 0 || std::ferror(fp_))
      ok = 0, snprintf(why, sizeof(why), "a write failed: %s", strerror(errno));
    else if (FILE *r = std::fopen((path_ + ".partial").c_str(), "rb")) {
      char buf[1 << 16];
      size_t got;
      while ((got = std::fread(buf, 1, sizeof(buf), r)) > 0)
        text.append(buf, got);
      if (std::ferror(r))
        ok = 0, snprintf(why, sizeof(why), "cannot read it back: %s", strerror(errno));
      std::fclose(r);
    } else
      ok = 0, snprintf(why, sizeof(why), "cannot read it back: %s", strerror(errno));
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCallMPI(MPI_Bcast(why, sizeof(why), MPI_CHAR, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "checkpoint: output %s.partial: %s", path_.c_str(), why);
  PetscFunctionReturn(0);
}

PartialFile::~PartialFile() {
  if (fp_)
    std::fclose(fp_);
}

} // namespace icepd
