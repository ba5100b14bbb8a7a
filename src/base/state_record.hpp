// A component's restart state: named numbers and byte strings, written as one record (a
// checkpoint stores each record as one checksummed dataset, io/checkpoint_h5.hpp).  Every
// component that carries state from step to step saves and loads its own record (Stateful), so
// the checkpoint lists no component's fields and a new field cannot be forgotten by it.
#pragma once
#include <petscsys.h>

#include <map>
#include <string>

namespace icepd {

class StateRecord {
public:
  void set(const std::string &key, double v);
  void set(const std::string &key, long long v);
  void set_bytes(const std::string &key, const std::string &b);
  std::string bytes() const; // the record, serialised (doubles exact: hexadecimal)
  // Reads bytes(); `where` names the record in the error if the bytes are not a record.
  PetscErrorCode parse(MPI_Comm comm, const std::string &b, const std::string &where);
  bool has(const std::string &key) const {
    return num_.count(key) || bytes_.count(key);
  }
  // A key the record lacks is an error naming the record and the key (a checkpoint of an older
  // version or a damaged one); get_or leaves *v as it is.
  PetscErrorCode get(MPI_Comm comm, const char *key, double *v) const;
  PetscErrorCode get(MPI_Comm comm, const char *key, long long *v) const;
  PetscErrorCode get_bytes(MPI_Comm comm, const char *key, std::string *b) const;
  const std::string &where() const {
    return where_;
  }

private:
  std::map<std::string, std::string> num_;   // key -> the number's text
  std::map<std::string, std::string> bytes_; // key -> raw bytes
  std::string where_;
};

// A component with restart state.  per_rank: each rank saves and loads its own record (state tied
// to the decomposition, such as a list of local indices); otherwise rank 0's record is saved and
// every rank loads it.  Both calls are collective.
class Stateful {
public:
  virtual ~Stateful() = default;
  virtual bool per_rank() const {
    return false;
  }
  virtual PetscErrorCode save_state(MPI_Comm comm, StateRecord &r) const = 0;
  virtual PetscErrorCode load_state(MPI_Comm comm, const StateRecord &r) = 0;
};

} // namespace icepd
