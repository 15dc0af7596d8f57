// How mpctune writes its outputs (cli/output.hpp), run as a user runs it: what the path names
// decides how, and nothing that is not a regular file is ever replaced.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_mpctune.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kSource = MPCTUNE_SOURCE_DIR;
const std::string kConfig = "examples/hdct_1to3_upshift.yaml";

using mpctune_test::RunResult;
using mpctune_test::slurp;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::set<std::string> names_in(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

mode_t lstat_mode(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 ? st.st_mode : 0;
}

mode_t current_umask() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return mask;
}

/// Each test in a fresh folder of its own (a tmpfs mounted in it is unmounted at the end).
class Writes : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = (fs::temp_directory_path() / "mpctune_write_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(name.data()), nullptr) << std::strerror(errno);
    dir_ = name;
    fs::create_directory(dir_ / "run");
  }

  void TearDown() override {
    if (!mounted_.empty() && ::umount2(mounted_.c_str(), 0) != 0) {
      ADD_FAILURE() << "cannot unmount " << mounted_ << ": " << std::strerror(errno);
      ::umount2(mounted_.c_str(), MNT_DETACH);
    }
    std::error_code ignored;
    fs::remove_all(dir_, ignored);  // does not follow the links into /dev
  }

  /// Runs mpctune with `args` (shell words) from the source folder, `env` added to its
  /// environment, its output in dir_/run.
  RunResult mpctune(const std::string& args, const std::string& env = "") {
    return mpctune_test::run_mpctune(dir_ / "run", args, env);
  }

  /// The JSON report of `command` on the example, as --json - prints it.
  std::string expected_json(const std::string& command) {
    const RunResult r = mpctune(command + " " + kConfig + " --json -");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("{\n", 0), 0u) << r.out;
    return r.out;
  }

  fs::path dir_;
  std::string mounted_;
};

// Run as root, this used to replace the device node with a regular file holding the report.
TEST_F(Writes, DevFullIsWrittenThroughAndStaysADevice) {
  if (!S_ISCHR(lstat_mode("/dev/full"))) GTEST_SKIP() << "no character device /dev/full here";
  const RunResult r = mpctune("tune " + kConfig + " --json /dev/full");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("cannot write /dev/full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::strerror(ENOSPC)), std::string::npos) << r.err;
  EXPECT_TRUE(S_ISCHR(lstat_mode("/dev/full"))) << "/dev/full is no longer a character device";
  for (const std::string& name : names_in("/dev"))
    EXPECT_NE(name.rfind("full.tmp", 0), 0u) << "left behind: /dev/" << name;
}

// A named pipe is opened and written, not replaced: the report arrives at its reader.
TEST_F(Writes, FifoCarriesTheReportToItsReader) {
  const std::string expected = expected_json("design");
  const fs::path fifo = dir_ / "report.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  // Non-blocking, so that the reader never hangs if nothing opens the pipe: it reads until the
  // program has ended and the pipe is drained.
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  std::atomic<bool> finished{false};
  std::string received;
  std::thread reader([&] {
    char buffer[4096];
    for (;;) {
      const bool writer_gone = finished.load();  // before the read: then 0 means drained
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) {
        received.append(buffer, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0 && writer_gone) break;
      if (n < 0 && errno != EAGAIN && errno != EINTR) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const RunResult r = mpctune("design " + kConfig + " --json " + quoted(fifo));
  finished = true;
  reader.join();
  ::close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received, expected);
  EXPECT_TRUE(S_ISFIFO(lstat_mode(fifo))) << "the FIFO was replaced";
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"report.fifo", "run"}));
}

// A link is followed, in another folder and relative to its own, and the file it names is
// replaced there; the link stays a link, the file keeps its mode.
TEST_F(Writes, LinkToAFileStaysALink) {
  const std::string expected = expected_json("design");
  fs::create_directories(dir_ / "links");
  fs::create_directories(dir_ / "files");
  const fs::path file = dir_ / "files/report.json", link = dir_ / "links/report.json";
  std::ofstream(file) << "the earlier report\n";
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);  // 0600
  fs::create_symlink("../files/report.json", link);
  const RunResult r = mpctune("design " + kConfig + " --json " + quoted(link));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  EXPECT_EQ(fs::read_symlink(link), "../files/report.json");
  EXPECT_EQ(slurp(file), expected);
  EXPECT_EQ(lstat_mode(file) & 07777, 0600u) << "the mode was not kept";
  EXPECT_EQ(names_in(dir_ / "links"), std::set<std::string>{"report.json"});
  EXPECT_EQ(names_in(dir_ / "files"), std::set<std::string>{"report.json"});
}

// A dangling link: the file it names is created (0644 less the umask), the link stays.
TEST_F(Writes, DanglingLinkCreatesTheFileItNames) {
  const std::string expected = expected_json("design");
  const fs::path link = dir_ / "report.json", file = dir_ / "new.json";
  fs::create_symlink("new.json", link);
  const RunResult r = mpctune("design " + kConfig + " --json " + quoted(link));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  ASSERT_TRUE(S_ISREG(lstat_mode(file))) << "the file the link names was not created";
  EXPECT_EQ(slurp(file), expected);
  EXPECT_EQ(lstat_mode(file) & 07777, 0644u & ~current_umask());
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"new.json", "report.json", "run"}));
}

// A regular file that is replaced keeps its permissions.
TEST_F(Writes, ReplacedFileKeepsItsMode) {
  const std::string expected = expected_json("design");
  const fs::path file = dir_ / "report.json";
  std::ofstream(file) << "the earlier report\n";
  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);
  const RunResult r = mpctune("design " + kConfig + " --json " + quoted(file));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(file), expected);
  EXPECT_EQ(lstat_mode(file) & 07777, 0640u);
  // The permissions only: a set-user-ID bit is not handed to a file that may have a new owner.
  ASSERT_EQ(::chmod(file.c_str(), 04750), 0);
  const RunResult again = mpctune("design " + kConfig + " --json " + quoted(file));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(lstat_mode(file) & 07777, 0750u);
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"report.json", "run"}));
}

// What /dev/stdout is: a link to a character device (here /dev/null), written through; both
// stay as they were.
TEST_F(Writes, LinkToACharacterDeviceIsWrittenThrough) {
  if (!S_ISCHR(lstat_mode("/dev/null"))) GTEST_SKIP() << "no character device /dev/null here";
  const fs::path link = dir_ / "null.json";
  fs::create_symlink("/dev/null", link);
  const RunResult r = mpctune("design " + kConfig + " --json " + quoted(link));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  EXPECT_EQ(fs::read_symlink(link), "/dev/null");
  EXPECT_TRUE(S_ISCHR(lstat_mode("/dev/null")));
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"null.json", "run"}));
}

// And the link /dev/stdout leads to, /proc/self/fd/1, with standard output a pipe: readlink
// names no file there ("pipe:[1234]"), yet the report goes through the pipe.
TEST_F(Writes, LinkToStandardOutputOnAPipe) {
  if (!fs::exists("/proc/self/fd/1")) GTEST_SKIP() << "no /proc/self/fd here";
  const std::string expected = expected_json("design");
  const fs::path link = dir_ / "stdout.json", piped = dir_ / "run/piped", code = dir_ / "run/code";
  fs::create_symlink("/proc/self/fd/1", link);
  const std::string command = "cd " + quoted(kSource) + " && { '" MPCTUNE_EXE "' design " + kConfig + " --json " +
                              quoted(link) + " 2>" + quoted(dir_ / "run/stderr") + "; echo $? >" + quoted(code) +
                              "; } | cat >" + quoted(piped);
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(slurp(code), "0\n") << slurp(dir_ / "run/stderr");
  const std::string out = slurp(piped);
  ASSERT_GE(out.size(), expected.size());
  EXPECT_EQ(out.substr(out.size() - expected.size()), expected);  // after the text report
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"run", "stdout.json"}));
}

// A full file system: exit 6, the earlier file as it was, no temporary file left, for the JSON
// report and for a figure (whose plotter does not report its failed writes).
TEST_F(Writes, FullFileSystemLeavesTheEarlierFile) {
  const fs::path small = dir_ / "small";
  fs::create_directory(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=64k") != 0) {
    GTEST_SKIP() << "cannot mount a 64 KiB tmpfs on " << small << " (" << std::strerror(errno)
                 << "): this test needs root, outside a container that forbids mounts";
  }
  mounted_ = small.string();
  const fs::path json = small / "report.json", figure = small / "figure.svg";
  std::ofstream(json) << "{\"the earlier report\": true}\n";
  std::ofstream(figure) << "<svg>the earlier figure</svg>\n";
  {  // fill the rest
    const int fd = ::open((small / "fill").c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0) << std::strerror(errno);
    const std::string block(4096, 'x');
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    EXPECT_EQ(errno, ENOSPC);
    ::close(fd);
  }
  struct statvfs fs_stat {};
  ASSERT_EQ(::statvfs(small.c_str(), &fs_stat), 0);
  ASSERT_EQ(fs_stat.f_bavail, 0u) << "the tmpfs is not full";
  const std::string json_before = slurp(json), figure_before = slurp(figure);
  const std::set<std::string> names{"figure.svg", "fill", "report.json"};

  const RunResult r = mpctune("tune " + kConfig + " --json " + quoted(json));
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("cannot write " + json.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::strerror(ENOSPC)), std::string::npos) << r.err;
  EXPECT_EQ(slurp(json), json_before);
  EXPECT_EQ(names_in(small), names);

  const RunResult plot = mpctune("sim " + kConfig + " --plot " + quoted(figure));
  EXPECT_EQ(plot.exit_code, 6) << plot.err;
  EXPECT_NE(plot.err.find("cannot write " + figure.string()), std::string::npos) << plot.err;
  EXPECT_EQ(slurp(figure), figure_before);
  EXPECT_EQ(names_in(small), names);
}

// A directory is no target: exit 6, and neither it nor its folder changes; the same through a
// link to it.
TEST_F(Writes, DirectoryIsRefusedAndUntouched) {
  const fs::path target = dir_ / "out/report.json";
  fs::create_directories(target);
  std::ofstream(target / "inside.txt") << "kept\n";
  fs::create_directory_symlink("out/report.json", dir_ / "link.json");
  for (const fs::path& path : {target, dir_ / "link.json"}) {
    const RunResult r = mpctune("design " + kConfig + " --json " + quoted(path));
    EXPECT_EQ(r.exit_code, 6) << r.err;
    EXPECT_NE(r.err.find("cannot write " + path.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::strerror(EISDIR)), std::string::npos) << r.err;
    EXPECT_TRUE(S_ISDIR(lstat_mode(target)));
    EXPECT_TRUE(S_ISLNK(lstat_mode(dir_ / "link.json"))) << "the link was replaced";
    EXPECT_EQ(names_in(target), std::set<std::string>{"inside.txt"});
    EXPECT_EQ(slurp(target / "inside.txt"), "kept\n");
    EXPECT_EQ(names_in(dir_ / "out"), std::set<std::string>{"report.json"});
    EXPECT_EQ(names_in(dir_), (std::set<std::string>{"link.json", "out", "run"}));
  }
}

// A figure goes the same ways: through a link to a file in another folder, replaced there...
TEST_F(Writes, FigureThroughALinkStaysALink) {
  fs::create_directories(dir_ / "figures");
  const fs::path link = dir_ / "figure.svg", file = dir_ / "figures/speed.svg";
  std::ofstream(file) << "<svg>the earlier figure</svg>\n";
  fs::create_symlink("figures/speed.svg", link);
  const RunResult r = mpctune("sim " + kConfig + " --plot " + quoted(link));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  const std::string svg = slurp(file);
  EXPECT_GT(svg.size(), 20000u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"figure.svg", "figures", "run"}));
  EXPECT_EQ(names_in(dir_ / "figures"), std::set<std::string>{"speed.svg"});
}

// ...and through a link to a device, drawn into $TMPDIR and copied through, the copy removed.
TEST_F(Writes, FigureToADeviceIsWrittenThrough) {
  if (!S_ISCHR(lstat_mode("/dev/full"))) GTEST_SKIP() << "no character device /dev/full here";
  fs::create_directory(dir_ / "tmp");
  const fs::path link = dir_ / "figure.png";
  fs::create_symlink("/dev/full", link);
  const RunResult r = mpctune("sim " + kConfig + " --plot " + quoted(link), "TMPDIR=" + quoted(dir_ / "tmp"));
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find(std::strerror(ENOSPC)), std::string::npos) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(link))) << "the link was replaced";
  EXPECT_TRUE(S_ISCHR(lstat_mode("/dev/full")));
  EXPECT_TRUE(fs::is_empty(dir_ / "tmp")) << "the copy was left behind";
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"figure.png", "run", "tmp"}));
}

// An output never replaces an input or another output of the run (cli/output.hpp,
// check_distinct_files): one file by identity, whether named by the same text, another path, a
// link or a dangling link, is refused with exit 2 naming both options, and every file stays as
// it was. Writing twice through a character device replaces nothing and is allowed.
TEST_F(Writes, AnOutputNeverReplacesAnInputOrAnotherOutput) {
  const fs::path config = dir_ / "c.yaml", link = dir_ / "link.yaml", dangling = dir_ / "dangling.json";
  fs::copy_file(kSource / kConfig, config);
  fs::create_symlink("c.yaml", link);
  fs::create_symlink("new.json", dangling);
  std::ofstream(dir_ / "earlier.h") << "the earlier header\n";
  const std::string text = slurp(config);
  struct Case {
    std::string args, options;
  };
  const std::string c = quoted(config);
  for (const Case& k : std::vector<Case>{
           {"tune " + c + " --json " + c, "CONFIG, --json"},
           {"tune " + c + " --csv " + quoted(link), "CONFIG, --csv"},
           {"tune " + c + " --csv " + quoted(dir_ / "." / "c.yaml"), "CONFIG, --csv"},
           {"tune " + c + " --header " + quoted(dir_ / "earlier.h") + " --json " + quoted(dir_ / "earlier.h"),
            "--json, --header"},
           {"tune " + c + " --json " + quoted(dangling) + " --csv " + quoted(dir_ / "new.json"), "--json, --csv"},
           {"tune " + c + " --set header.storage=calibration --header " + quoted(dir_ / "g.h") + " --csv " +
                quoted(dir_ / "g.c"),
            "--csv, --header's .c"},
           {"sweep " + c + " --set spec.overshoot=0.1:0.2:2 --json " + quoted(link), "CONFIG, --json"},
           {"compare " + c + " " + quoted(kSource / kConfig) + " --csv " + c, "CONFIG, --csv"},
           {"a2l --elf " + c + " --a2l " + quoted(link), "--elf, --a2l"},
           {"tune - --json " + c + " < " + c, "CONFIG, --json"},  // standard input reading the config
       }) {
    const RunResult r = mpctune(k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args << "\n" << r.err;
    EXPECT_NE(r.err.find("error: " + k.options + ": got"), std::string::npos) << k.args << "\n" << r.err;
    EXPECT_EQ(slurp(config), text) << k.args;
    EXPECT_EQ(slurp(dir_ / "earlier.h"), "the earlier header\n") << k.args;
    EXPECT_TRUE(S_ISLNK(lstat_mode(link)) && S_ISLNK(lstat_mode(dangling))) << k.args;
    EXPECT_EQ(names_in(dir_), (std::set<std::string>{"c.yaml", "dangling.json", "earlier.h", "link.yaml", "run"}))
        << k.args;
  }
  if (S_ISCHR(lstat_mode("/dev/null"))) {
    const RunResult r = mpctune("tune " + c + " --json /dev/null --csv /dev/null --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
}

// A signal during a write (a long sweep streaming --csv and --json) ends the program by that
// signal, as a shell loop expects; the temporary files are gone and the earlier outputs are as
// they were (cli/output.hpp, remove_temporary_files_on_signals).
TEST_F(Writes, SignalsLeaveNoTemporaryFile) {
  const fs::path csv = dir_ / "rows.csv", json = dir_ / "rows.json";
  std::ofstream(csv) << "the earlier rows\n";
  // A long sweep streaming both files, SIGHUP ignored when asked (as nohup leaves it).
  const auto start_sweep = [&](bool ignore_hangup) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (ignore_hangup) ::signal(SIGHUP, SIG_IGN);
      if (::chdir(MPCTUNE_SOURCE_DIR) != 0) ::_exit(127);
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::execl(MPCTUNE_EXE, MPCTUNE_EXE, "sweep", kConfig.c_str(), "--set", "spec.overshoot=0.05:0.3:400", "--set",
              "spec.settling_time_s=0.3:0.6:400", "--csv", csv.c_str(), "--json", json.c_str(), "--quiet",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  };
  // Once both temporary files exist, the rows are being written.
  const auto temporaries = [&] {
    int n = 0;
    for (const std::string& name : names_in(dir_)) n += name.find(".tmp") != std::string::npos;
    return n;
  };
  const auto wait_for_temporaries = [&] {
    for (int waited = 0; temporaries() < 2 && waited < 60000; waited += 10) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return temporaries();
  };
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    const pid_t pid = start_sweep(false);
    ASSERT_GE(pid, 0) << std::strerror(errno);
    ASSERT_EQ(wait_for_temporaries(), 2) << "the sweep's temporary files never appeared";
    ASSERT_EQ(::kill(pid, signal), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << "status " << status;
    EXPECT_EQ(names_in(dir_), (std::set<std::string>{"rows.csv", "run"})) << "signal " << signal;
    EXPECT_EQ(slurp(csv), "the earlier rows\n");
  }
  // A signal the parent ignores (nohup's SIGHUP) stays ignored: the run goes on.
  const pid_t pid = start_sweep(true);
  ASSERT_GE(pid, 0) << std::strerror(errno);
  ASSERT_EQ(wait_for_temporaries(), 2) << "the sweep's temporary files never appeared";
  ASSERT_EQ(::kill(pid, SIGHUP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "an ignored SIGHUP ended the run";
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"rows.csv", "run"}));
}

}  // namespace
