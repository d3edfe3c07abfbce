// Faults as tests (issue 11): two writers on one target, a stale lock, a full disk, a read-only
// folder, special files; each leaves the target as it was and says why.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_support.hpp"

namespace {

using h2vtol::test::CliRun;
using h2vtol::test::has;
using h2vtol::test::run_cli;

const std::string kBaseline = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml";

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "h2vtol_faults_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CliFaults, ALiveLockRefusesASecondWriter) {
  const std::string dir = fresh_dir("lock");
  const std::string out = dir + "/r.h5";
  std::ofstream(out) << "first run's file";
  std::ofstream(out + ".lock") << getpid() << "\n";  // this process: alive
  const CliRun r = run_cli("run " + kBaseline + " --samples 100 --force --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "another run (pid " + std::to_string(getpid()) + ") is writing " + out))
      << r.output;
  EXPECT_EQ(read_all(out), "first run's file");
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove_all(dir);
}

TEST(CliFaults, AStaleLockIsTakenOver) {
  const std::string dir = fresh_dir("stale");
  const std::string out = dir + "/r.h5";
  std::ofstream(out + ".lock") << 2147483647 << "\n";  // no such process
  std::ofstream(out + ".partial") << "left by a killed run";
  const CliRun r = run_cli("run " + kBaseline + " --samples 2000 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove_all(dir);
}

TEST(CliFaults, AZombiesLockIsTakenOver) {
  // A run killed while its parent does not reap it (mpirun tearing a job down, a container whose
  // first process reaps nothing) is a zombie: kill(pid, 0) still succeeds, but it writes nothing.
  const std::string dir = fresh_dir("zombie");
  const std::string out = dir + "/r.h5";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  // Not reaped until the end of the test: a zombie once it has exited.
  for (int i = 0; i < 200; ++i) {
    std::string stat = read_all("/proc/" + std::to_string(child) + "/stat");
    if (stat.find(") Z ") != std::string::npos) break;
    usleep(10000);
  }
  std::ofstream(out + ".lock") << child << "\n";
  const CliRun r = run_cli("run " + kBaseline + " --samples 2000 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  waitpid(child, nullptr, 0);
  std::filesystem::remove_all(dir);
}

TEST(CliFaults, TwoConcurrentWritersOnOneTarget) {
  // Whichever takes the lock first writes; the other is refused and touches nothing.
  const std::string dir = fresh_dir("concurrent");
  const std::string out = dir + "/r.h5";
  const std::string exe = H2VTOL_EXE;
  const std::string cmd = "sh -c '" + exe + " run " + kBaseline + " --samples 3000000 --out " + out +
                          " > " + dir + "/a.log 2>&1; echo $? > " + dir + "/a.rc' & sleep 0.3; " +
                          exe + " run " + kBaseline + " --samples 1000 --force --out " + out + " > " +
                          dir + "/b.log 2>&1; echo $? > " + dir + "/b.rc; wait";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string a = read_all(dir + "/a.rc"), b = read_all(dir + "/b.rc");
  const std::string refused = "another run (pid ";
  const bool a_refused = has(read_all(dir + "/a.log"), refused);
  const bool b_refused = has(read_all(dir + "/b.log"), refused);
  EXPECT_NE(a_refused, b_refused) << read_all(dir + "/a.log") << read_all(dir + "/b.log");
  EXPECT_EQ(a_refused ? a : b, "2\n");
  EXPECT_EQ(a_refused ? b : a, "0\n");
  EXPECT_TRUE(std::filesystem::is_regular_file(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::filesystem::remove_all(dir);
}

// A 1 MiB tmpfs at `dir` (root only); false when it cannot be mounted.
bool mount_small_tmpfs(const std::string& dir) {
  return geteuid() == 0 && ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=1m") == 0;
}

TEST(CliFaults, AFullDiskLeavesTheTargetAsItWas) {
  const std::string dir = fresh_dir("full");
  if (!mount_small_tmpfs(dir)) GTEST_SKIP() << "needs root and tmpfs to fill a small disk";
  const std::string out = dir + "/keep.h5";
  std::ofstream(out) << "a good file";
  // 20 000 samples need about 3 MB: the 1 MiB disk fills while the run writes.
  const CliRun r = run_cli("run " + kBaseline + " --samples 20000 --force --out " + out);
  EXPECT_EQ(r.exit_code, 6) << r.output;  // not a crash at exit (was 139)
  EXPECT_TRUE(has(r.output, out + ": ")) << r.output;
  EXPECT_TRUE(has(r.output, "disk full or I/O error")) << r.output;
  EXPECT_EQ(read_all(out), "a good file");
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  const CliRun o = run_cli("optimize " + std::string(H2VTOL_SOURCE_DIR) +
                           "/studies/robust_design.toml --samples 200000 --max-evaluations 1 "
                           "--check-samples 1000 --quiet --out " + dir + "/o.h5");
  EXPECT_NE(o.exit_code, 139) << o.output;
  ::umount(dir.c_str());
  std::filesystem::remove_all(dir);
}

TEST(CliFaults, AReadOnlyFolderIsRefusedBeforeAnyComputation) {
  const std::string dir = fresh_dir("readonly");
  if (!mount_small_tmpfs(dir) ||
      ::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=1m") != 0) {
    ::umount(dir.c_str());
    GTEST_SKIP() << "needs root and tmpfs to make a read-only folder";
  }
  for (const std::string& cmd :
       {"run " + kBaseline + " --samples 100000000 --out " + dir + "/r.h5",
        "optimize " + std::string(H2VTOL_SOURCE_DIR) + "/studies/robust_design.toml --out " + dir + "/o.h5",
        "simulate " + std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml --out " + dir + "/s.h5",
        "size " + kBaseline + " --as-built " + dir + "/b.toml"}) {
    const CliRun r = run_cli(cmd);  // 10^8 samples would take a minute: refused at once
    EXPECT_EQ(r.exit_code, 6) << cmd << "\n" << r.output;
    EXPECT_TRUE(has(r.output, "is not writable")) << r.output;
  }
  ::umount(dir.c_str());
  std::filesystem::remove_all(dir);
}

}  // namespace
