// Writing results to a path, or to standard output for "-". What a path names decides how
// (lstat first, see write_output); a write never replaces anything that is not a regular file.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mpctune::cli {

/// A file could not be written (exit 6). The target is left as it was.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file the command line names, with the option that names it ("--json", "CONFIG").
struct NamedFile {
  std::string option;
  std::string path;
};

/// Refuses, before any work, a run in which an output would replace an input or another output
/// of the same run: throws Error(kInvalidInput) naming both options. Files are compared by
/// identity, not by the text of their paths: the device and inode after following links, and,
/// for an output that does not exist yet, its folder's device and inode and its name (what a
/// dangling link names counts as the output). An input "-" is the regular file standard input
/// reads, if it reads one; an output "-" is standard output, not compared ("-" twice is checked
/// by the commands). A character device (/dev/null) is written through, never replaced, so it is
/// not compared. A path that cannot be looked up is left to the read or the write, which report it.
void check_distinct_files(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

/// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGPIPE that remove the temporary file of
/// every write in progress (write_output, write_outputs, StagedOutput), then restore the default
/// action and raise the signal again, so that the program ends by it and a shell loop sees that.
/// The outputs already in place are left as they were: a target is only ever renamed over.
void remove_temporary_files_on_signals();

/// Writes `content` to `path`, or to stdout when path is "-":
/// - a regular file or a missing path is replaced atomically: a temporary file in the same
///   folder, fsync, rename over it; an existing file keeps its permissions (rwx bits, not
///   set-user-ID, set-group-ID or sticky), a new file gets 0644 less the umask;
/// - a symbolic link is followed (also a dangling one) and the file it names is written by
///   these rules, so the link stays a link;
/// - anything else that exists (a character device such as /dev/full, a FIFO) is written
///   through: opened for writing, never created, truncated or replaced;
/// - a directory is an error.
/// Throws WriteError naming the path and the system's reason; no temporary file is left.
void write_output(const std::string& path, const std::string& content);

/// Writes several files that belong together (a header and its source file) by the rules of
/// write_output: each is staged and written in full first, and only then are they renamed into
/// place, one after the other. When any cannot be staged or written, none is touched; only a
/// rename that fails after an earlier one succeeded (the folder vanished, say) leaves the
/// earlier file new. Not for "-".
void write_outputs(const std::vector<std::pair<std::string, std::string>>& files);

/// The same write for a writer that needs a file name of its own (PLplot): the constructor
/// decides the target by write_output's rules and creates an empty temporary file, next to the
/// resolved target when it is to be replaced, in $TMPDIR (or /tmp) when it is written through.
/// The writer fills temp_path() in place; commit() then renames it over the target or copies
/// its bytes through. Without a commit the destructor removes the temporary file.
class StagedOutput {
 public:
  /// `suffix` ends the temporary file's name (".svg": writers that go by the extension).
  /// Throws WriteError.
  StagedOutput(const std::string& path, const std::string& suffix);
  ~StagedOutput();
  StagedOutput(StagedOutput&& other) noexcept;
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// A scratch file for a writer's output that goes nowhere but back to the program (a figure
  /// to be inlined): in $TMPDIR (or /tmp), removed by the destructor. commit() is not for it.
  static StagedOutput scratch(const std::string& suffix);

  const std::string& temp_path() const { return temp_; }
  /// What the writer put into temp_path(). Throws WriteError.
  std::string contents() const;
  /// Writes `content` into the temporary file (for a writer that has it in memory). Throws
  /// WriteError.
  void write(const std::string& content);
  /// Throws WriteError; the target is then left as it was.
  void commit();

 private:
  StagedOutput() = default;
  std::string target_;  // the path with every link followed
  std::string shown_;   // for messages
  bool through_ = false;
  std::string temp_;
  int fd_ = -1;
};

}  // namespace mpctune::cli
