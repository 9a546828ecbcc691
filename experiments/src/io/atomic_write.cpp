#include "passivearm/experiments/io/atomic_write.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <vector>

#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm::experiments {

namespace fs = std::filesystem;

std::string TemporaryPathFor(const std::string& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char suffix[64];
  std::snprintf(suffix, sizeof(suffix), ".tmp.%ld.%016llx", static_cast<long>(::getpid()),
                static_cast<unsigned long long>(rng()));
  return path + suffix;
}

namespace {

fs::path FolderOf(const fs::path& target) {
  return target.parent_path().empty() ? fs::path(".") : target.parent_path();
}

// Whether `name` is a temporary `<prefix><pid>.<random>` whose process no longer runs.
bool IsStaleTemporary(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return false;
  char* rest = nullptr;
  const long pid = std::strtol(name.c_str() + prefix.size(), &rest, 10);
  if (rest == name.c_str() + prefix.size() || *rest != '.') return false;
  if (pid > 0 && pid <= 0x7fffffffL && ::kill(static_cast<pid_t>(pid), 0) == 0) return false;
  if (pid > 0 && pid <= 0x7fffffffL && errno == EPERM) return false;  // alive, another user's
  return true;
}

// The temporaries' names in each folder this process has written to, listed at its first write
// there and taken off as the writes of their files remove them: a scan of the folder at every
// write made a sweep's writes quadratic in its runs (a 100 000-run sweep read 5·10⁹).
struct ListedTemporaries {
  std::mutex mutex;
  std::map<std::string, std::vector<std::string>> by_folder;
};

ListedTemporaries& Listed() {
  static ListedTemporaries listed;
  return listed;
}

// RemoveStaleTemporaries for a write of `path`, with the folder read at the first write only.
void RemoveListedStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = FolderOf(target);
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  const std::string key = fs::absolute(dir, ec).lexically_normal().string();
  if (ec) return;
  std::vector<std::string> stale;
  {
    ListedTemporaries& listed = Listed();
    const std::lock_guard<std::mutex> lock(listed.mutex);
    const auto [folder, first] = listed.by_folder.try_emplace(key);
    std::vector<std::string>& names = folder->second;
    if (first) {
      for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::string name = it->path().filename().string();
        if (name.find(".tmp.") != std::string::npos) names.push_back(std::move(name));
      }
    }
    for (auto it = names.begin(); it != names.end();) {
      if (it->rfind(prefix, 0) != 0) {
        ++it;
        continue;
      }
      if (IsStaleTemporary(*it, prefix)) stale.push_back(*it);
      it = names.erase(it);  // an entry of a live process is that process's to remove
    }
  }
  for (const std::string& name : stale) {
    std::error_code remove_error;
    fs::remove(dir / name, remove_error);  // a link itself, not its target
  }
}

}  // namespace

void RemoveStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = FolderOf(target);
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!IsStaleTemporary(it->path().filename().string(), prefix)) continue;
    std::error_code remove_error;
    fs::remove(it->path(), remove_error);  // a link itself, not its target
  }
}

std::string ReadTextFile(const std::string& path, const std::string& field, std::size_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw InvalidInput(field, path + ": expected a readable file, got none");
  if (!fs::is_regular_file(st))
    throw InvalidInput(field, path + ": expected a regular file, got " +
                                  (fs::is_directory(st) ? "a directory" : "a device or pipe"));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > max_bytes) {
    throw InvalidInput(field, path + ": expected at most " + std::to_string(max_bytes >> 20) +
                                  " MiB, got " + std::to_string(size >> 20) + " MiB");
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    throw InvalidInput(field, path + ": expected a readable file, got " + std::strerror(errno));
  const std::size_t got = std::fread(text.data(), 1, text.size(), f);
  std::fclose(f);
  text.resize(got);
  return text;
}

void RequireNewOrOverwrite(const std::string& path, bool overwrite) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec)) && !overwrite) {
    throw InvalidInput("output",
                       path + ": expected a new file (or --overwrite), got an existing one");
  }
}

void RequireWritableFolderFor(const std::string& path) {
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    throw InvalidInput(
        "output", folder.string() + ": expected a folder that can be made, got " + ec.message());
  }
  const std::string probe = TemporaryPathFor(path);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InvalidInput("output", folder.string() +
                                     ": expected a folder files can be written to, got " +
                                     std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

void WriteFileAtomically(const std::string& path, std::string_view text, bool overwrite) {
  RequireNewOrOverwrite(path, overwrite);
  const fs::path target(path);
  if (!target.parent_path().empty()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
  }
  RemoveListedStaleTemporaries(path);
  const std::string tmp = TemporaryPathFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path + ": cannot create a file there (" + std::strerror(errno) + ")");
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t w = ::write(fd, text.data() + written, text.size() - written);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw IoError(path + ": writing failed (" + why + ")");
    }
    written += static_cast<size_t>(w);
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw IoError(path + ": writing failed (" + why + ")");
  }
}

}  // namespace passivearm::experiments
