// Raw values in and out of a model's checkpoint stream (same machine, same build: a checkpoint
// is a restart file, not an exchange format).
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

namespace pdsim {

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void get(std::istream& in, T* v) {
  in.read(reinterpret_cast<char*>(v), sizeof *v);
}

// A model checkpoint starts with its magic string, the terminating NUL included
// (e.g. "pdsim-sdof-checkpoint-1"), so that a checkpoint of another model, or no checkpoint at
// all, is refused before any number is read.
inline void write_checkpoint_header(std::ostream& out, const char* magic) {
  out.write(magic, static_cast<std::streamsize>(std::strlen(magic) + 1));
}

// Reads and checks the header write_checkpoint_header wrote. Throws std::runtime_error
// "<model> restore: not <article> <model> checkpoint (expected header `<magic>`)"; the article
// is the one the model's name takes read aloud ("an sdof", "a modal").
inline void read_checkpoint_header(std::istream& in, const char* magic, const char* model,
                                   const char* article = "a") {
  std::string header(std::strlen(magic) + 1, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  if (!in || std::memcmp(header.data(), magic, header.size()) != 0)
    throw std::runtime_error(std::string(model) + " restore: not " + article + " " + model +
                             " checkpoint (expected header `" + magic + "`)");
}

// Reads a model checkpoint's numbers, each of which must be finite (`names` for the message): a
// corrupt or forged file is refused before the model takes any of them. Throws
// std::runtime_error "<model> restore: the checkpoint's <name> is nan" (or "... is truncated").
template <size_t N>
std::array<double, N> get_finite_values(std::istream& in, const char* model, const std::array<const char*, N>& names) {
  std::array<double, N> v{};
  for (double& x : v) get(in, &x);
  if (!in) throw std::runtime_error(std::string(model) + " restore: the checkpoint is truncated");
  for (size_t i = 0; i < N; ++i)
    if (!std::isfinite(v[i]))
      throw std::runtime_error(std::string(model) + " restore: the checkpoint's " + names[i] + " is " + std::to_string(v[i]));
  return v;
}

// Throws unless the restored time and frequency can be a run's (>= 0).
inline void check_time_and_frequency(const char* model, double t, double frequency) {
  if (t < 0 || frequency < 0)
    throw std::runtime_error(std::string(model) + " restore: the checkpoint's time " + std::to_string(t) + " s or frequency " +
                             std::to_string(frequency) + " Hz is negative");
}

}  // namespace pdsim
