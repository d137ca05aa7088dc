// Raw values in and out of a model's checkpoint stream (same machine, same build: a checkpoint
// is a restart file, not an exchange format).
#pragma once

#include <istream>
#include <ostream>

namespace pdsim {

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void get(std::istream& in, T* v) {
  in.read(reinterpret_cast<char*>(v), sizeof *v);
}

}  // namespace pdsim
