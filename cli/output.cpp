#include "output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <utility>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune::cli {
namespace {

/// The temporary files of the writes in progress, for the signal handler to remove: fixed slots,
/// so that the handler reads them without allocating or locking (a path too long for a slot, or
/// more files at once than slots, is simply not removed on a signal).
constexpr int kTempSlots = 64;
constexpr std::size_t kTempPathBytes = 4096;
struct TempSlot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
  char path[kTempPathBytes];
};
TempSlot g_temps[kTempSlots];

void track_temp(const std::string& path) {
  if (path.size() >= kTempPathBytes) return;
  for (TempSlot& slot : g_temps) {
    int free = 0;
    if (!slot.state.compare_exchange_strong(free, 1)) continue;
    std::memcpy(slot.path, path.c_str(), path.size() + 1);
    slot.state.store(2);
    return;
  }
}

void forget_temp(const std::string& path) {
  for (TempSlot& slot : g_temps) {
    if (slot.state.load() == 2 && path == slot.path) {
      slot.state.store(0);
      return;
    }
  }
}

/// Removes a temporary file that is not to be renamed into place, and forgets it.
void discard_temp(const std::string& path) {
  ::unlink(path.c_str());
  forget_temp(path);
}

extern "C" void remove_temps_and_reraise(int signal) {
  for (TempSlot& slot : g_temps) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
  // SA_RESETHAND has restored the default action: the signal, raised again, is delivered when
  // this handler returns, so the shell sees the program end by it.
  ::raise(signal);
}

[[noreturn]] void fail(const std::string& shown, const std::string& what, int error) {
  throw WriteError("cannot write " + shown + ": " + (what.empty() ? "" : what + ": ") + std::strerror(error));
}

/// Where a path leads, decided by lstat before anything is written.
struct Target {
  std::string path;      // the file to write: `path` with every symbolic link followed
  std::string shown;     // for messages: the path as given, and what it leads to if that differs
  bool through = false;  // exists and is not a regular file: write into it, never replace it
  bool exists = false;   // a regular file: its permissions are kept
  mode_t mode = 0;
};

constexpr int kMaxLinks = 40;  // Linux's limit for a path lookup

/// Follows the symbolic link `link` one step: what it names, relative to the link's folder.
std::string read_link(const std::string& link, const std::string& shown, std::size_t size_hint) {
  std::string name(std::max<std::size_t>(size_hint, 255) + 1, '\0');
  const ssize_t n = ::readlink(link.c_str(), name.data(), name.size());
  if (n < 0) fail(shown, "cannot read the link " + link, errno);
  if (static_cast<std::size_t>(n) == name.size()) fail(shown, "cannot read the link " + link, ENAMETOOLONG);
  name.resize(static_cast<std::size_t>(n));
  const auto slash = link.rfind('/');
  return (!name.empty() && name.front() == '/') || slash == std::string::npos ? name : link.substr(0, slash + 1) + name;
}

Target resolve_target(const std::string& path) {
  Target t;
  t.path = path;
  t.shown = path;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return t;  // a new file; a missing folder fails at its creation
    fail(path, "", errno);
  }
  if (S_ISLNK(st.st_mode)) {
    // What the kernel finds at the end: also through the links of /proc/self/fd that
    // /dev/stdout leads to, which readlink answers with names such as "pipe:[1234]".
    struct stat end {};
    if (::stat(path.c_str(), &end) == 0) {
      if (S_ISDIR(end.st_mode)) fail(path, "", EISDIR);
      if (!S_ISREG(end.st_mode)) {
        t.through = true;  // opened by the path as given
        if (char* real = ::realpath(path.c_str(), nullptr)) {
          t.shown = path + " (a link to " + real + ")";
          std::free(real);
        }
        return t;
      }
    } else if (errno != ENOENT) {
      fail(path, "", errno);
    }
    // A regular file or a dangling link: the name at the end of the chain is replaced or created.
    for (int links = 0; S_ISLNK(st.st_mode); ++links) {
      if (links == kMaxLinks) fail(path, "", ELOOP);
      t.path = read_link(t.path, path, static_cast<std::size_t>(st.st_size));
      t.shown = path + " (a link to " + t.path + ")";
      if (::lstat(t.path.c_str(), &st) != 0) {
        if (errno == ENOENT) return t;
        fail(t.shown, "", errno);
      }
    }
  }
  if (S_ISDIR(st.st_mode)) fail(t.shown, "", EISDIR);
  t.through = !S_ISREG(st.st_mode);
  t.exists = !t.through;
  t.mode = st.st_mode & 0777;  // not set-user-ID and the like: the new file may have a new owner
  return t;
}

/// What makes two paths one file (check_distinct_files).
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  std::string name;  // "" for a file that exists; else the name in the folder (device, inode)
  bool operator==(const FileIdentity& o) const { return device == o.device && inode == o.inode && name == o.name; }
};

/// None for a character device, a path that cannot be looked up, and "-" as an output (standard
/// output); "-" as an input is the regular file standard input reads, if it reads one.
std::optional<FileIdentity> identity(const std::string& path, bool input) {
  if (path.empty()) return std::nullopt;
  struct stat st {};
  if (path == "-") {
    if (input && ::fstat(STDIN_FILENO, &st) == 0 && S_ISREG(st.st_mode)) return FileIdentity{st.st_dev, st.st_ino, ""};
    return std::nullopt;
  }
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISCHR(st.st_mode)) return std::nullopt;
    return FileIdentity{st.st_dev, st.st_ino, ""};
  }
  if (errno != ENOENT) return std::nullopt;
  std::string target;
  try {
    target = resolve_target(path).path;  // what a dangling link names
  } catch (const WriteError&) {
    return std::nullopt;
  }
  const auto slash = target.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : target.substr(0, slash);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  if (name.empty() || ::stat(folder.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino, name};
}

void write_all(int fd, const char* data, std::size_t size, const std::string& shown) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(shown, "write failed", errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

/// Opens the existing `target` for writing, without creating, truncating or replacing it, and
/// writes `content` into it.
void write_through(const Target& target, const std::string& content) {
  const int fd = ::open(target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) fail(target.shown, "cannot open", errno);
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(target.shown, "cannot inspect", errno);
    // Replaced by a regular file since the lstat: writing into it would leave old bytes behind.
    if (S_ISREG(st.st_mode)) throw WriteError("cannot write " + target.shown + ": it became a regular file meanwhile");
    write_all(fd, content.data(), content.size(), target.shown);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) fail(target.shown, "write failed", errno);
}

/// Creates `base` + ".tmp<pid>-<n>" + `suffix` (the first n free) for reading and writing, with
/// the mode of the file it is to replace, or `mode` less the umask. Returns the descriptor.
int create_temp(const std::string& base, const std::string& suffix, const Target& target, mode_t mode,
                std::string* temp) {
  static unsigned serial = 0;
  for (int attempt = 0;; ++attempt) {
    *temp = base + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + suffix;
    track_temp(*temp);  // before it exists: a signal right after the open still removes it
    const int fd = ::open(temp->c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd < 0) {
      forget_temp(*temp);
      if (errno == EEXIST && attempt < 100) continue;
      const int error = errno;
      const std::string name = *temp;
      temp->clear();
      fail(target.shown, "cannot create " + name, error);
    }
    if (target.exists && ::fchmod(fd, target.mode) != 0) {
      const int error = errno;
      ::close(fd);
      discard_temp(*temp);
      const std::string name = *temp;
      temp->clear();
      fail(target.shown, "cannot set the mode of " + name, error);
    }
    return fd;
  }
}

/// Flushes and closes `fd`, the temporary file `temp`, and renames it over the target. On
/// failure the temporary file is removed and the target left as it was.
void rename_over(int fd, const std::string& temp, const Target& target) {
  const bool synced = ::fsync(fd) == 0;
  const int sync_error = errno;
  const bool closed = ::close(fd) == 0;
  const int close_error = errno;
  if (!synced || !closed) {
    discard_temp(temp);
    fail(target.shown, "cannot flush " + temp, synced ? close_error : sync_error);
  }
  if (::rename(temp.c_str(), target.path.c_str()) != 0) {
    const int error = errno;
    discard_temp(temp);
    fail(target.shown, "cannot rename " + temp + " to it", error);
  }
  forget_temp(temp);
}

std::string temp_folder() {
  const char* tmpdir = std::getenv("TMPDIR");
  return tmpdir != nullptr && tmpdir[0] != '\0' ? tmpdir : "/tmp";
}

}  // namespace

void check_distinct_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
  std::vector<std::pair<const NamedFile*, FileIdentity>> seen;
  for (const NamedFile& f : inputs) {
    if (auto id = identity(f.path, true)) seen.emplace_back(&f, *id);
  }
  const std::size_t input_count = seen.size();
  for (const NamedFile& f : outputs) {
    const auto id = identity(f.path, false);
    if (!id) continue;
    for (std::size_t i = 0; i < seen.size(); ++i) {
      if (!(seen[i].second == *id)) continue;
      const NamedFile& other = *seen[i].first;
      const bool same_text = other.path == f.path;
      throw Error(
          ErrorKind::kInvalidInput, other.option + ", " + f.option,
          quoted(other.path) + (same_text ? " for both" : " and " + quoted(f.path) + ", one file"),
          i < input_count ? "an output other than the input " + other.option : "a file of its own for each output");
    }
    seen.emplace_back(&f, *id);
  }
}

void write_output(const std::string& path, const std::string& content) {
  if (path == "-") {
    std::cout << content << std::flush;
    if (!std::cout) throw WriteError("cannot write to standard output");
    return;
  }
  const Target target = resolve_target(path);
  if (target.through) {
    write_through(target, content);
    return;
  }
  std::string temp;
  const int fd = create_temp(target.path, "", target, 0644, &temp);
  try {
    write_all(fd, content.data(), content.size(), target.shown);
  } catch (...) {
    ::close(fd);
    discard_temp(temp);
    throw;
  }
  rename_over(fd, temp, target);
}

StagedOutput::StagedOutput(const std::string& path, const std::string& suffix) {
  const Target target = resolve_target(path);
  target_ = target.path;
  shown_ = target.shown;
  through_ = target.through;
  // A private copy when written through: no temporary file in /dev, say.
  fd_ = through_ ? create_temp(temp_folder() + "/mpctune", suffix, target, 0600, &temp_)
                 : create_temp(target.path, suffix, target, 0644, &temp_);
}

StagedOutput StagedOutput::scratch(const std::string& suffix) {
  StagedOutput out;
  out.through_ = true;
  Target target;
  target.shown = suffix + " scratch file";
  out.shown_ = target.shown;
  out.fd_ = create_temp(temp_folder() + "/mpctune", suffix, target, 0600, &out.temp_);
  return out;
}

StagedOutput::StagedOutput(StagedOutput&& other) noexcept
    : target_(std::move(other.target_)),
      shown_(std::move(other.shown_)),
      through_(other.through_),
      temp_(std::move(other.temp_)),
      fd_(other.fd_) {
  other.temp_.clear();
  other.fd_ = -1;
}

StagedOutput::~StagedOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) {
    discard_temp(temp_);
  }
}

void remove_temporary_files_on_signals() {
  struct sigaction action {};
  action.sa_handler = remove_temps_and_reraise;
  action.sa_flags = static_cast<int>(SA_RESETHAND);  // an unsigned constant on Linux
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    // A signal the parent ignores stays ignored: nohup's SIGHUP, a background job's SIGINT.
    struct sigaction old {};
    if (::sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(signal, &action, nullptr);
  }
}

std::string StagedOutput::contents() const {
  std::string content;
  if (::lseek(fd_, 0, SEEK_SET) != 0) fail(shown_, "cannot read back " + temp_, errno);
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(shown_, "cannot read back " + temp_, errno);
    if (n == 0) break;
    content.append(buffer, static_cast<std::size_t>(n));
  }
  return content;
}

void StagedOutput::write(const std::string& content) { write_all(fd_, content.data(), content.size(), shown_); }

void write_outputs(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<StagedOutput>> staged;
  for (const auto& [path, content] : files) {
    staged.push_back(std::make_unique<StagedOutput>(path, ""));
    staged.back()->write(content);
  }
  for (const auto& file : staged) file->commit();
}

void StagedOutput::commit() {
  Target target;
  target.path = target_;
  target.shown = shown_;
  target.through = through_;
  if (through_) {
    write_through(target, contents());
    return;  // the destructor removes the copy
  }
  const int fd = fd_;
  fd_ = -1;
  const std::string temp = temp_;
  temp_.clear();  // rename_over removes it on failure
  rename_over(fd, temp, target);
}

}  // namespace mpctune::cli
