// crashreel: starts the program, crashreel-main beside it, with glibc's malloc asked to back
// its heaps with transparent huge pages where the kernel offers them on request
// (GLIBC_TUNABLES glibc.malloc.hugetlb=1, added to the caller's tunables; glibc reads them only
// when a program starts, so the program cannot set them for itself). A 300-frame 720p movie
// (Job A) took 50,000 page faults, two thirds of them in x264's thread as it filled its frame
// pool, at about 12 us each on the development machines; with the tunable about 6,000, and the
// movie 1.5-2 % faster (docs/rendering-notes.md). The program keeps this process (exec): its
// id, signals and exit status are the command's.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

int main(int, char** argv) {
  std::string program = "crashreel-main";
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    const std::string path(self, static_cast<std::size_t>(n));
    program = path.substr(0, path.rfind('/') + 1) + program;
  }
  const char* given = std::getenv("GLIBC_TUNABLES");
  std::string tunables = given ? given : "";
  if (tunables.find("glibc.malloc.hugetlb") == std::string::npos) {
    if (!tunables.empty()) tunables += ':';
    tunables += "glibc.malloc.hugetlb=1";
    ::setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  }
  ::execv(program.c_str(), argv);
  std::fprintf(stderr, "crashreel: cannot start %s: %s\n", program.c_str(), std::strerror(errno));
  return 2;
}
