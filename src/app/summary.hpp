// A run's summary: summary.txt (key: value lines, for people and grep) and summary.json (the same
// keys for scripts: a number where the value is one, null for a time of something that did not
// happen, -1 in summary.txt, else a string; a digest is always a string).
#pragma once
#include <petscsys.h>

#include <string>
#include <vector>

namespace icepd {

struct SummaryEntry {
  enum Kind { number, never, text } kind = text;
  std::string key, value; // value as written in summary.txt
  double x = 0;           // the number (kind number)
};
// The entries of a summary.txt in its order (none if it cannot be read).
std::vector<SummaryEntry> read_summary(const std::string &path);
// A JSON string literal of s (quotes and backslashes escaped, control characters dropped).
std::string json_string(const std::string &s);
// DIR/summary.json from DIR/summary.txt (rank 0 of comm writes; whole-file output).
PetscErrorCode write_summary_json(MPI_Comm comm, const std::string &dir);

} // namespace icepd
