// pdsim-test-fd-lister [ARG...]: what a child process was given, one item per line:
//   fds 0 1 2 ...        its open descriptors (/proc/self/fd, less the one that lists them)
//   own_group yes|no     whether it leads its own process group
//   cwd DIR
//   arg ARG              each argument, verbatim
// It stands in for gnuplot and MBDyn in the tests of what those children inherit.
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return 1;
  std::vector<int> fds;
  for (dirent* e = readdir(dir); e != nullptr; e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    const int fd = std::atoi(e->d_name);
    if (fd != dirfd(dir)) fds.push_back(fd);
  }
  closedir(dir);
  std::sort(fds.begin(), fds.end());
  std::printf("fds");
  for (int fd : fds) std::printf(" %d", fd);
  std::printf("\nown_group %s\n", getpgrp() == getpid() ? "yes" : "no");
  char cwd[4096];
  std::printf("cwd %s\n", getcwd(cwd, sizeof cwd) != nullptr ? cwd : "?");
  for (int i = 1; i < argc; ++i) std::printf("arg %s\n", argv[i]);
  return 0;
}
