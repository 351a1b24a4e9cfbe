// SIGINT and SIGTERM in the middle of a run: the real program (build/crashreel) in a child
// process, signalled once its temporary output exists; it must stop with the shell's code for
// the signal (128 + N) and leave nothing under the requested name, nor temporary files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/test_support.hpp"

namespace crashreel {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  bool signalled_mid_run = false;  // the signal went out before the child ended
  int status = 0;                  // waitpid's
};

// Whether `pid` has installed a handler for `signal` (its SigCgt mask in /proc): before that, a
// signal would end it the default way, which is not what is tested.
bool Catches(pid_t pid, int signal) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigCgt:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1)) & 1;
  return false;
}

// Runs crashreel with `args`, sends `signal` as soon as it catches it and `started()` holds,
// and waits.
Outcome RunAndSignal(const std::vector<std::string>& args, int signal,
                     const std::function<bool()>& started) {
  const std::string program = std::string(CRASHREEL_BINARY_DIR) + "/crashreel";
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome o;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    if (::waitpid(pid, &o.status, WNOHANG) == pid) return o;  // ended before it was signalled
    if (Catches(pid, signal) && started()) {
      ::kill(pid, signal);
      o.signalled_mid_run = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!o.signalled_mid_run) ::kill(pid, SIGKILL);
  ::waitpid(pid, &o.status, 0);
  return o;
}

// Names in `dir` (hidden temporary files included).
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

bool HasHidden(const fs::path& dir) {
  for (const auto& name : Entries(dir))
    if (name.front() == '.') return true;
  return false;
}

void ExpectStoppedBy(const Outcome& o, int signal) {
  ASSERT_TRUE(o.signalled_mid_run) << "the run ended before its temporary output appeared";
  ASSERT_TRUE(WIFEXITED(o.status)) << "killed by the signal instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(o.status), 128 + signal);
}

std::string Scene() { return test::SourcePath("assets/runs/provisional/scene.yaml").string(); }

TEST(Interrupt, RenderLeavesNoMovie) {
  const fs::path dir = test::ScratchDir("interrupt_render");
  const Outcome o = RunAndSignal({"render", Scene(), "-o", (dir / "movie.mp4").string()}, SIGINT,
                                 [&] { return HasHidden(dir); });
  ExpectStoppedBy(o, SIGINT);
  EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
}

TEST(Interrupt, StillsLeaveNoneOfTheStills) {
  const fs::path dir = test::ScratchDir("interrupt_still");
  std::vector<std::string> args = {"still", Scene(), "-o", (dir / "s_{t}.png").string()};
  for (int k = 0; k <= 20; ++k) {
    args.push_back("--time");
    args.push_back(std::to_string(0.01 * k));
  }
  const Outcome o = RunAndSignal(args, SIGTERM, [&] { return HasHidden(dir); });
  ExpectStoppedBy(o, SIGTERM);
  EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
}

TEST(Interrupt, SimulateLeavesNoRunFolder) {
  const fs::path dir = test::ScratchDir("interrupt_simulate");
  const fs::path config =
      test::WriteFile(dir, "long.yaml", "pulse: far25-562-test2\nduration_ms: 2000\n");
  const fs::path run = dir / "run";
  const Outcome o = RunAndSignal({"simulate", config.string(), "-o", run.string(), "--quiet"},
                                 SIGINT, [&] { return fs::exists(run); });
  ExpectStoppedBy(o, SIGINT);
  EXPECT_FALSE(fs::exists(run));
  EXPECT_THAT(Entries(dir), ::testing::ElementsAre("long.yaml"));
}

TEST(Interrupt, SimulateIntoAnExistingFolderLeavesItAsItWas) {
  const fs::path dir = test::ScratchDir("interrupt_simulate_existing");
  const fs::path config =
      test::WriteFile(dir, "long.yaml", "pulse: far25-562-test2\nduration_ms: 2000\n");
  const fs::path run = dir / "run";
  test::WriteFile(run, "notes.txt", "mine");
  // The temporary files appear only after the simulation (2 s of it, seconds to run): signal
  // 0.3 s after the program is ready for it, during the simulation.
  std::optional<std::chrono::steady_clock::time_point> ready;
  const Outcome o =
      RunAndSignal({"simulate", config.string(), "-o", run.string(), "--quiet"}, SIGINT, [&] {
        if (!ready) ready = std::chrono::steady_clock::now();
        return std::chrono::steady_clock::now() - *ready > std::chrono::milliseconds(300);
      });
  ExpectStoppedBy(o, SIGINT);
  EXPECT_THAT(Entries(run), ::testing::ElementsAre("notes.txt"));
}

TEST(Interrupt, DemoLeavesNoDemoFolder) {
  const fs::path dir = test::ScratchDir("interrupt_demo");
  const Outcome o =
      RunAndSignal({"demo", "-o", (dir / "demo").string()}, SIGINT, [&] { return HasHidden(dir); });
  ExpectStoppedBy(o, SIGINT);
  EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
}

// `crashreel` is a launcher (tools/crashreel/launcher/main.cpp): the command goes on in the same
// process as crashreel-main, with glibc's hugetlb tunable added to the caller's tunables, and
// signals and the exit status are the program's.
TEST(Launcher, TheProgramRunsInItsProcessWithTheMallocTunable) {
  const fs::path dir = test::ScratchDir("launcher");
  const std::string program = std::string(CRASHREEL_BINARY_DIR) + "/crashreel";
  const std::string movie = (dir / "movie.mp4").string(), scene = Scene();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("GLIBC_TUNABLES", "glibc.malloc.check=0", 1);
    ::execl(program.c_str(), program.c_str(), "render", scene.c_str(), "-o", movie.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string exe, environ;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  while (std::chrono::steady_clock::now() < give_up) {
    ASSERT_NE(::waitpid(pid, &status, WNOHANG), pid) << "ended before it was looked at";
    if (Catches(pid, SIGINT)) {  // the program's handler: the launcher has become it
      std::error_code ec;
      exe = fs::read_symlink("/proc/" + std::to_string(pid) + "/exe", ec).filename().string();
      std::ifstream in("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
      environ.assign(std::istreambuf_iterator<char>(in), {});
      ::kill(pid, SIGINT);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(exe, "crashreel-main");
  // The caller's tunable kept, the launcher's after it (glibc's loader splits the string in
  // place as it parses it, where /proc shows it: a NUL instead of the ':').
  EXPECT_THAT(environ, ::testing::HasSubstr("GLIBC_TUNABLES=glibc.malloc.check=0"));
  EXPECT_THAT(environ, ::testing::HasSubstr("glibc.malloc.hugetlb=1"));
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
}

// Without crashreel-main beside it the launcher says which program it could not start and why,
// and exits 2 (not 1: nothing was read, no input is at fault).
TEST(Launcher, AMissingProgramIsNamedWithExitTwo) {
  const fs::path dir = test::ScratchDir("launcher_alone");
  const fs::path alone = dir / "crashreel";
  fs::copy_file(fs::path(CRASHREEL_BINARY_DIR) / "crashreel", alone);
  const fs::path err = dir / "err.txt";
  const int status =
      std::system(("'" + alone.string() + "' --version 2> '" + err.string() + "'").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(test::Slurp(err), "crashreel: cannot start " + (dir / "crashreel-main").string() +
                                  ": No such file or directory\n");
}

}  // namespace
}  // namespace crashreel
