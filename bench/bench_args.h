// Whole-number flag values of the bench programs. atoi would read "4k" as 4 and "x" as 0, and a
// bench would then time something else than asked; a value that is not a whole number in range
// is refused instead, with the program, the flag, the value and what to give (exit 2 by the
// caller).
#pragma once

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace pdsim::bench {

// `value` of `flag` as a whole number >= `least` into *out; false (after saying why on stderr)
// otherwise. `what` names what the number is, for the message.
inline bool parse_count(const char* program, const std::string& flag, const std::string& value, int least,
                        const char* what, int* out) {
  errno = 0;
  char* end = nullptr;
  const long v = value.empty() ? 0 : std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE || v < least || v > INT_MAX) {
    std::fprintf(stderr, "%s: %s '%s': give %s as a whole number >= %d\n", program, flag.c_str(), value.c_str(),
                 what, least);
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

// A comma-separated list of such numbers (--particles 1000,10000), each >= `least`.
inline bool parse_counts(const char* program, const std::string& flag, const std::string& value, int least,
                         const char* what, std::vector<int>* out) {
  std::vector<int> list;
  const std::string label = flag + " (in '" + value + "')";
  for (size_t from = 0;; ) {  // every item, an empty one too ("1000,,10", "1000,")
    const size_t comma = value.find(',', from);
    int v = 0;
    if (!parse_count(program, label, value.substr(from, comma - from), least, what, &v)) return false;
    list.push_back(v);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  *out = list;
  return true;
}

// main's body: `run`, with an exception it throws (a scene the flags asked for that cannot be
// built, e.g. --particles 10: the scaled cavity holds none) turned into its message and exit 2,
// as for any bad input, not an abort.
inline int run_guarded(const char* program, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
}

}  // namespace pdsim::bench
