#include "app/summary.hpp"

#include "base/files.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace icepd {

std::vector<SummaryEntry> read_summary(const std::string &path) {
  std::vector<SummaryEntry> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const size_t c = line.find(": ");
    if (c == std::string::npos)
      continue;
    SummaryEntry e;
    e.key = line.substr(0, c);
    e.value = line.substr(c + 2);
    char *end = nullptr;
    const double x = std::strtod(e.value.c_str(), &end);
    if (!e.value.empty() && end && *end == 0 && std::isfinite(x) && e.key.find("digest") == std::string::npos) {
      const bool time = e.key.size() > 7 && !e.key.compare(e.key.size() - 7, 7, "_time_s");
      e.kind = time && x == -1 ? SummaryEntry::never : SummaryEntry::number;
      e.x = x;
    }
    out.push_back(e);
  }
  return out;
}

std::string json_string(const std::string &s) {
  std::string r = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\')
      r += '\\';
    if ((unsigned char)ch >= 0x20)
      r += ch;
  }
  return r + "\"";
}

PetscErrorCode write_summary_json(MPI_Comm comm, const std::string &dir) {
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string body;
  if (rank == 0) {
    for (const SummaryEntry &e : read_summary(dir + "/summary.txt"))
      body += std::string(body.empty() ? "{\n" : ",\n") + "  " + json_string(e.key) + ": " +
              (e.kind == SummaryEntry::number ? e.value : e.kind == SummaryEntry::never ? "null" : json_string(e.value));
    body += body.empty() ? "{}\n" : "\n}\n";
  }
  PartialFile js;
  PetscCall(js.open(comm, dir + "/summary.json"));
  if (FILE *f = js.fp())
    std::fputs(body.c_str(), f);
  PetscCall(js.commit());
  PetscFunctionReturn(0);
}

} // namespace icepd
