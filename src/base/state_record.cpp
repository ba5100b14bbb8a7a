#include "base/state_record.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace icepd {

// The format: lines "n KEY TEXT" for numbers, "b KEY LENGTH" followed by LENGTH raw bytes and a
// newline for byte strings.  Keys have no spaces.
void StateRecord::set(const std::string &key, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%a", v); // exact round trip
  num_[key] = buf;
}

void StateRecord::set(const std::string &key, long long v) {
  num_[key] = std::to_string(v);
}

void StateRecord::set_bytes(const std::string &key, const std::string &b) {
  bytes_[key] = b;
}

std::string StateRecord::bytes() const {
  std::string s;
  for (const auto &kv : num_)
    s += "n " + kv.first + " " + kv.second + "\n";
  for (const auto &kv : bytes_)
    s += "b " + kv.first + " " + std::to_string(kv.second.size()) + "\n" + kv.second + "\n";
  return s;
}

PetscErrorCode StateRecord::parse(MPI_Comm comm, const std::string &b, const std::string &where) {
  PetscFunctionBeginUser;
  where_ = where;
  num_.clear(), bytes_.clear();
  size_t p = 0;
  while (p < b.size()) {
    const size_t eol = b.find('\n', p);
    PetscCheck(eol != std::string::npos, comm, PETSC_ERR_FILE_UNEXPECTED, "%s: the state record is cut short at byte %zu",
               where.c_str(), p);
    const std::string line = b.substr(p, eol - p);
    const size_t s1 = line.find(' '), s2 = s1 == std::string::npos ? s1 : line.find(' ', s1 + 1);
    PetscCheck(line.size() > 2 && (line[0] == 'n' || line[0] == 'b') && s1 == 1 && s2 != std::string::npos, comm,
               PETSC_ERR_FILE_UNEXPECTED, "%s: not a state record (line '%.60s')", where.c_str(), line.c_str());
    const std::string key = line.substr(2, s2 - 2), val = line.substr(s2 + 1);
    p = eol + 1;
    if (line[0] == 'n') {
      num_[key] = val;
      continue;
    }
    char *end = nullptr;
    const unsigned long long len = std::strtoull(val.c_str(), &end, 10);
    PetscCheck(end && !*end && len < b.size() && p + len < b.size() && b[p + len] == '\n', comm,
               PETSC_ERR_FILE_UNEXPECTED, "%s: the bytes of '%s' do not fit the record", where.c_str(), key.c_str());
    bytes_[key] = b.substr(p, len);
    p += len + 1;
  }
  PetscFunctionReturn(0);
}

// A number by key, parsed whole by conv (strtod or strtoll): a missing key or a bad number is an
// error naming the record.
template <class T, class Conv> static PetscErrorCode get_number(MPI_Comm comm, const std::map<std::string, std::string> &num,
                                                                const std::string &where, const char *key, T *v, Conv conv) {
  PetscFunctionBeginUser;
  const auto it = num.find(key);
  PetscCheck(it != num.end(), comm, PETSC_ERR_FILE_UNEXPECTED, "%s: no '%s' in the state record (a checkpoint of another version?)",
             where.c_str(), key);
  char *end = nullptr;
  *v = conv(it->second.c_str(), &end);
  PetscCheck(end && end != it->second.c_str() && !*end, comm, PETSC_ERR_FILE_UNEXPECTED, "%s: '%s' is '%s', not a number",
             where.c_str(), key, it->second.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode StateRecord::get(MPI_Comm comm, const char *key, double *v) const {
  return get_number(comm, num_, where_, key, v, [](const char *s, char **e) { return std::strtod(s, e); });
}

PetscErrorCode StateRecord::get(MPI_Comm comm, const char *key, long long *v) const {
  return get_number(comm, num_, where_, key, v, [](const char *s, char **e) { return std::strtoll(s, e, 10); });
}

PetscErrorCode StateRecord::get_bytes(MPI_Comm comm, const char *key, std::string *b) const {
  PetscFunctionBeginUser;
  const auto it = bytes_.find(key);
  PetscCheck(it != bytes_.end(), comm, PETSC_ERR_FILE_UNEXPECTED, "%s: no '%s' in the state record (a checkpoint of another version?)",
             where_.c_str(), key);
  *b = it->second;
  PetscFunctionReturn(0);
}

} // namespace icepd
