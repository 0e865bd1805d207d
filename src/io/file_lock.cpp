#include "io/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

namespace shz::io {

using FileKey = std::pair<dev_t, ino_t>;

struct FileLock::Held {
  int fd;
  FileKey key;
  ~Held();
};

namespace {

// The locks this process holds, by file: flock conflicts between two open
// files even in one process, and a process must not lock itself out.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<FileKey, std::weak_ptr<FileLock::Held>>& registry() {
  static std::map<FileKey, std::weak_ptr<FileLock::Held>> r;
  return r;
}
std::shared_ptr<FileLock::Held> held_here(const FileKey& k) {
  std::lock_guard<std::mutex> g(registry_mutex());
  const auto it = registry().find(k);
  return it == registry().end() ? nullptr : it->second.lock();
}

std::string os_error(int e) { return std::strerror(e); }

// Filesystems that cannot lock at all, as opposed to a lock someone holds.
bool locking_unsupported(int e) { return e == ENOLCK || e == ENOSYS || e == EOPNOTSUPP || e == EINVAL; }

std::string hostname() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

LockHolder read_holder(int fd, bool other_process = true) {
  // The holder writes its record right after taking the lock; a moment's
  // wait keeps a reader from catching the previous holder's record.
  if (other_process) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::string text(4096, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  LockHolder h;
  if (n <= 0) return h;
  text.resize(static_cast<std::size_t>(n));
  try {
    const auto j = nlohmann::json::parse(text);
    h.pid = j.value("pid", 0L);
    h.host = j.value("host", std::string());
    h.command = j.value("command", std::string());
    h.since = j.value("since", std::string());
  } catch (const std::exception&) {
  }
  return h;
}

}  // namespace

std::string LockHolder::describe() const {
  std::string s = pid > 0 ? "process " + std::to_string(pid) : std::string("a process (pid not yet recorded)");
  if (!host.empty()) s += " on host " + host;
  if (!command.empty() || !since.empty()) {
    s += " (" + command;
    if (!since.empty()) s += (command.empty() ? "since " : " since ") + since;
    s += ")";
  }
  return s;
}

FileLock::Held::~Held() {
  {
    std::lock_guard<std::mutex> g(registry_mutex());
    const auto it = registry().find(key);
    if (it != registry().end() && it->second.expired()) registry().erase(it);
  }
  ::close(fd);  // releases the flock
}

FileLock FileLock::acquire(const std::string& path, const std::string& command) {
  FileLock l;
  l.path_ = path;
  // O_RDWR: flock over NFS is emulated with write locks, which need it.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open lock file '" + path + "': " + os_error(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot stat lock file '" + path + "': " + os_error(e));
  }
  const FileKey key{st.st_dev, st.st_ino};
  // A few tries over a tenth of a second: probe() takes the lock shared for
  // an instant, and must not make a starting process give up.
  int err = 0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    if (auto mine = held_here(key)) {
      ::close(fd);
      l.held_ = std::move(mine);
      return l;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      err = 0;
      break;
    }
    err = errno;
    if (err == EINTR) continue;
    if (err != EWOULDBLOCK) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (err == EWOULDBLOCK) {
    LockHolder h = read_holder(fd);
    ::close(fd);
    throw LockBusy("'" + path + "' is locked by " + h.describe(), h);
  }
  if (err != 0) {
    ::close(fd);
    if (!locking_unsupported(err)) throw std::runtime_error("cannot lock '" + path + "': " + os_error(err));
    l.unsupported_ = os_error(err);
    return l;
  }
  l.held_ = std::shared_ptr<Held>(new Held{fd, key});  // not make_shared(Held{...}): a temporary would close fd
  {
    std::lock_guard<std::mutex> g(registry_mutex());
    registry()[key] = l.held_;
  }
  const nlohmann::json rec = {{"pid", static_cast<long>(::getpid())}, {"host", hostname()}, {"command", command},
                              {"since", now_iso()}};
  const std::string text = rec.dump() + "\n";
  errno = 0;
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot write lock file '" + path + "': " + os_error(errno ? errno : EIO));
  return l;
}

LockProbe FileLock::probe(const std::string& path) {
  LockProbe p;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno != ENOENT) {
      p.state = LockProbe::Unknown;
      p.why = os_error(errno);
    }
    return p;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && held_here({st.st_dev, st.st_ino})) {
    p.state = LockProbe::Held;
    p.mine = true;
    p.holder = read_holder(fd, false);
    ::close(fd);
    return p;
  }
  int r;
  do r = ::flock(fd, LOCK_SH | LOCK_NB);
  while (r != 0 && errno == EINTR);
  if (r == 0) {
    ::flock(fd, LOCK_UN);
  } else if (errno == EWOULDBLOCK) {
    p.state = LockProbe::Held;
    p.holder = read_holder(fd);
  } else {
    p.state = LockProbe::Unknown;
    p.why = os_error(errno);
  }
  ::close(fd);
  return p;
}

}  // namespace shz::io
