// Output files are written whole: rows go to NAME.partial, which is renamed to NAME only
// when the run ends as asked, so a crash never leaves a truncated file that looks complete.
#pragma once
#include <petscsys.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace icepd {

// Where -scene NAME finds options/NAME.opts: $ICEPD_OPTIONS_DIR, else the source tree's options/.
std::string options_dir();
// A data file an option names (a structure's mesh): as given if it exists (absolute, or relative to
// the working folder), else relative to options_dir(), so a preset can name the files beside it;
// "" if neither exists.
std::string find_data_file(const std::string &given);

// Create the folder (and parents) and check it is writable; nothing is left in it.
PetscErrorCode ensure_output_dir(MPI_Comm comm, const std::string &dir);

// Remove what an earlier run left in the folder under IcePD's own output names (NAME and
// NAME.partial for each name given), so that no file of another run sits beside this run's;
// says how many.  Other files are left alone.
PetscErrorCode clear_earlier_output(MPI_Comm comm, const std::string &dir, const std::vector<std::string> &names);

class PartialFile {
public:
  PetscErrorCode open(MPI_Comm comm, const std::string &path); // rank 0 writes
  FILE *fp() const {
    return fp_;
  }
  PetscErrorCode commit(); // close and rename to the final name
  // A checkpoint: what the file holds so far (rank 0; "" elsewhere), flushed first.
  PetscErrorCode contents(std::string &text);
  // A restart: open() writes this text (the checkpoint's rows so far, header included) instead of
  // leaving the file empty; the caller then writes no header.
  void resume_with(std::string text) {
    resume_ = std::move(text);
    resumed_ = true;
  }
  bool resumed() const {
    return resumed_;
  }
  ~PartialFile();          // a file never committed stays as NAME.partial
  const std::string &path() const {
    return path_;
  }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  FILE *fp_ = nullptr;
  std::string path_, resume_;
  bool resumed_ = false;
};

} // namespace icepd
