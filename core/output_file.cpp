#include "core/output_file.hpp"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/errors.hpp"
#include "core/file_kind.hpp"

namespace mloco::core {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& reason) {
  throw InputError(path, field, reason, ExitCode::BadInput);
}

std::string errnoText(int e) {
  return std::strerror(e);
}

/// Kernel pseudo file systems whose "files" are interfaces, never outputs.
bool pseudoFileSystem(const std::string& dir) {
  struct statfs fs_info {};
  if (::statfs(dir.c_str(), &fs_info) != 0) return false;
  switch (static_cast<unsigned long>(fs_info.f_type)) {
    case PROC_SUPER_MAGIC:
    case SYSFS_MAGIC:
    case DEBUGFS_MAGIC:
    case DEVPTS_SUPER_MAGIC:
    case SECURITYFS_MAGIC:
    case CGROUP_SUPER_MAGIC:
    case CGROUP2_SUPER_MAGIC:
    case TRACEFS_MAGIC:
    case BPF_FS_MAGIC:
      return true;
    default:
      return false;
  }
}

/// Where writeOutputFile will put the bytes: the regular file to replace (a symbolic link resolved)
/// or the new file's path, its directory, and the mode of the file it replaces.
struct Target {
  std::string path;
  std::string dir;
  bool exists = false;
  struct stat st {};
};

std::string directoryOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

Target resolveTarget(const std::string& path, const std::string& field) {
  if (path.empty()) fail(path, field, "no output file name given");
  if (path.back() == '/') fail(path, field, "names a directory, not a file");
  Target t;
  t.path = path;
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) != 0) {
    const int e = errno;
    if (e != ENOENT) fail(path, field, "cannot be examined: " + errnoText(e));
  } else if (S_ISLNK(lst.st_mode)) {
    char resolved[PATH_MAX];
    if (!::realpath(path.c_str(), resolved))
      fail(path, field, "is a symbolic link that cannot be followed (" + errnoText(errno) + ")");
    struct stat st {};
    if (::stat(resolved, &st) != 0) fail(path, field, "is a dangling symbolic link");
    if (!S_ISREG(st.st_mode))
      fail(path, field,
           std::string("is a symbolic link to ") + resolved + ", which is " + fileKind(st.st_mode) +
               "; only regular files are replaced");
    t.path = resolved;
    t.exists = true;
    t.st = st;
  } else if (!S_ISREG(lst.st_mode)) {
    fail(path, field, "is " + fileKind(lst.st_mode) + "; only regular files are replaced by an output");
  } else {
    t.exists = true;
    t.st = lst;
  }
  t.dir = directoryOf(t.path);
  struct stat dst {};
  if (::stat(t.dir.c_str(), &dst) != 0) fail(path, field, "directory " + t.dir + " does not exist");
  if (!S_ISDIR(dst.st_mode)) fail(path, field, t.dir + " is not a directory");
  if (pseudoFileSystem(t.dir))
    fail(path, field, "lies on a kernel pseudo file system (such as /proc or /sys), not a place for output");
  return t;
}

std::string randomSuffix() {
  unsigned char bytes[8];
  if (::getrandom(bytes, sizeof bytes, 0) != static_cast<ssize_t>(sizeof bytes)) {
    std::random_device device;
    for (auto& b : bytes) b = static_cast<unsigned char>(device());
  }
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string out;
  for (unsigned char b : bytes) out += digits[b % 36];
  return out;
}

/// Creates a new temporary file in `dir`: "<dir>/.<name>.<random>.tmp", O_EXCL|O_NOFOLLOW.
int createTemporary(const std::string& dir, const std::string& name, std::string& temp_path, int& error) {
  const std::string stem = name.size() > 120 ? name.substr(0, 120) : name;
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_path = dir + "/." + stem + "." + randomSuffix() + ".tmp";
    const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    error = errno;
    if (error != EEXIST) return -1;
  }
  return -1;
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/// Probes that a new file can be created in `dir` (permissions, read-only mounts, full inode tables).
void probeDirectory(const std::string& dir, const std::string& path, const std::string& field) {
  std::string temp;
  int error = 0;
  const int fd = createTemporary(dir, "mloco-probe", temp, error);
  if (fd < 0) fail(path, field, "cannot create a file in " + dir + ": " + errnoText(error));
  ::close(fd);
  ::unlink(temp.c_str());
}

void checkTarget(const std::string& path, const std::vector<std::string>& inputs, const std::string& field,
                 bool probe) {
  const Target t = resolveTarget(path, field);
  for (const auto& input : inputs)
    if (!input.empty() &&
        (sameFile(path, input) || fs::path(path).lexically_normal() == fs::path(input).lexically_normal()))
      fail(path, field,
           "is also an input of this command (" + input + "); writing it would destroy that input");
  if (probe) probeDirectory(t.dir, path, field);
}

}  // namespace

void writeOutputFile(const std::string& path, const std::string& bytes) {
  const Target t = resolveTarget(path, "");
  std::string temp;
  int error = 0;
  const int fd = createTemporary(t.dir, fs::path(t.path).filename().string(), temp, error);
  if (fd < 0) fail(path, "", "cannot create a temporary file in " + t.dir + ": " + errnoText(error));
  const auto abandon = [&](const std::string& reason) {
    ::close(fd);
    ::unlink(temp.c_str());
    fail(path, "", reason);
  };
  if (t.exists) ::fchmod(fd, t.st.st_mode & 07777);  // best effort: keep the replaced file's permissions
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write (" + errnoText(errno) + ") after " + std::to_string(done) + " of " +
              std::to_string(bytes.size()) + " bytes");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) abandon("cannot flush the file to disk: " + errnoText(errno));
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    fail(path, "", "cannot close the file: " + errnoText(e));
  }
  // The target may have changed since it was examined: replace it only if it still is a regular file
  // (or still absent).
  struct stat now {};
  if (::lstat(t.path.c_str(), &now) == 0 && !S_ISREG(now.st_mode)) {
    ::unlink(temp.c_str());
    fail(path, "", "became " + fileKind(now.st_mode) + " while it was written; left untouched");
  }
  if (::rename(temp.c_str(), t.path.c_str()) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    fail(path, "", "cannot replace the file: " + errnoText(e));
  }
}

void checkOutputFile(const std::string& path, const std::vector<std::string>& inputs,
                     const std::string& field) {
  checkTarget(path, inputs, field, true);
}

void checkOutputDirectory(const std::string& dir, const std::vector<std::string>& names,
                          const std::vector<std::string>& inputs, const std::string& field) {
  if (dir.empty()) fail(dir, field, "no output directory given");
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) fail(dir, field, "is " + fileKind(st.st_mode) + ", not a directory");
    if (pseudoFileSystem(dir))
      fail(dir, field, "lies on a kernel pseudo file system (such as /proc or /sys)");
    probeDirectory(dir, dir, field);
    for (const auto& name : names) checkTarget((fs::path(dir) / name).string(), inputs, field, false);
    return;
  }
  if (errno != ENOENT && errno != ENOTDIR) fail(dir, field, "cannot be examined: " + errnoText(errno));
  // Not there yet: the nearest existing ancestor must be a directory that takes new entries.
  std::error_code ec;
  fs::path ancestor = fs::absolute(dir, ec).lexically_normal();
  while (ancestor.has_parent_path() && ancestor != ancestor.root_path()) {
    ancestor = ancestor.parent_path();
    struct stat ast {};
    if (::stat(ancestor.c_str(), &ast) != 0) {
      if (errno == ENOENT || errno == ENOTDIR) continue;
      fail(dir, field, "cannot examine " + ancestor.string() + ": " + errnoText(errno));
    }
    if (!S_ISDIR(ast.st_mode))
      fail(dir, field,
           ancestor.string() + " is " + fileKind(ast.st_mode) + ", so the directory cannot be created");
    if (pseudoFileSystem(ancestor.string()))
      fail(dir, field, "lies on a kernel pseudo file system (such as /proc or /sys)");
    probeDirectory(ancestor.string(), dir, field);
    return;
  }
  fail(dir, field, "no existing parent directory");
}

void createOutputDirectory(const std::string& dir, const std::string& field) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(dir, field, "cannot create the directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) fail(dir, field, "is not a directory");
}

}  // namespace mloco::core
