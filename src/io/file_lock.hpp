#pragma once
// Advisory whole-file locks (flock) that name their holder. The kernel drops
// a flock when its holder exits, SIGKILL included, so a lock can never be
// left stale; the file itself stays and is simply locked again. The holder
// writes its pid, host, command and start time into the file, so a second
// process can say who is in the way. A lock belongs to a process: taking it
// again in the process that holds it shares the one lock.
#include <memory>
#include <stdexcept>
#include <string>

namespace shz::io {

struct LockHolder {
  long pid = 0;  // 0: not known (the holder had not written the file yet)
  std::string host, command, since;
  // "process PID on host H (COMMAND since ISO-TIME)"
  std::string describe() const;
};

// Another process holds the lock.
class LockBusy : public std::runtime_error {
 public:
  LockBusy(const std::string& what, LockHolder h) : std::runtime_error(what), holder(std::move(h)) {}
  LockHolder holder;
};

struct LockProbe {
  enum State { Free, Held, Unknown } state = Free;
  LockHolder holder;  // Held: who
  bool mine = false;  // Held by this very process
  std::string why;    // Unknown: the OS reason
};

class FileLock {
 public:
  struct Held;  // the open, locked file; shared within the process

  // Takes an exclusive lock on `path` (created if missing) without waiting
  // beyond a moment (a probe holds it for an instant), and records this
  // process in it. Throws LockBusy naming the holder if another process holds
  // it, std::runtime_error (path + OS reason) if the file cannot be opened or
  // written. A filesystem without flock (some network mounts) gives a lock
  // that is not held(), with the reason in unsupported().
  static FileLock acquire(const std::string& path, const std::string& command);

  // Whether some process holds `path` locked, without taking it (a shared
  // lock for an instant); a missing file is Free.
  static LockProbe probe(const std::string& path);

  bool held() const { return held_ != nullptr; }
  const std::string& unsupported() const { return unsupported_; }
  const std::string& path() const { return path_; }

 private:
  std::shared_ptr<Held> held_;  // the last owner's release closes the file, dropping the flock
  std::string path_, unsupported_;
};

}  // namespace shz::io
