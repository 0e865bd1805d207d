#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace shz::io {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(err));
}

std::string parent_dir(const std::string& path) {
  auto p = std::filesystem::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

void fsync_path(const std::string& path, int flags) {
  int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path, errno);
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    // Some filesystems (tmpfs on old kernels, certain network mounts) refuse
    // fsync on directories; the rename is still as durable as they allow.
    if (!((flags & O_DIRECTORY) && (e == EINVAL || e == ENOTSUP))) fail("cannot fsync", path, e);
    return;
  }
  ::close(fd);
}

// ------------------------------------------------------- fault injection

struct FaultRule {
  std::string match;
  int error = 0;
  bool stop = false;
  long skip = 0;
  long seen = 0;
  bool spent = false;  // a STOP rule fires once
};

struct FaultRules {
  std::mutex m;
  bool loaded = false;
  std::vector<FaultRule> rules;
};

FaultRules& fault_rules() {
  static FaultRules r;
  return r;
}

std::vector<FaultRule> parse_rules(const char* env) {
  std::vector<FaultRule> out;
  if (!env || !*env) return out;
  const std::string s = env;
  auto bad = [&](const std::string& why) {
    return std::runtime_error("SHZ_FAULT_INJECT='" + s + "': " + why +
                              " (want ERR:SUBSTRING[:SKIP], ERR one of ENOSPC, EIO, EDQUOT, STOP)");
  };
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    const std::string item = s.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const auto c1 = item.find(':');
    if (c1 == std::string::npos) throw bad("rule '" + item + "' has no ':'");
    const std::string err = item.substr(0, c1);
    std::string rest = item.substr(c1 + 1);
    FaultRule r;
    const auto c2 = rest.rfind(':');
    if (c2 != std::string::npos) {
      const std::string n = rest.substr(c2 + 1);
      char* end = nullptr;
      r.skip = std::strtol(n.c_str(), &end, 10);
      if (n.empty() || *end != '\0' || r.skip < 0) throw bad("bad SKIP '" + n + "'");
      rest = rest.substr(0, c2);
    }
    if (rest.empty()) throw bad("rule '" + item + "' has an empty SUBSTRING");
    r.match = rest;
    if (err == "ENOSPC") r.error = ENOSPC;
    else if (err == "EIO") r.error = EIO;
    else if (err == "EDQUOT") r.error = EDQUOT;
    else if (err == "STOP") r.stop = true;
    else throw bad("unknown ERR '" + err + "'");
    out.push_back(r);
  }
  return out;
}

}  // namespace

InjectedFault injected_fault(const std::string& path) {
  FaultRules& fr = fault_rules();
  std::lock_guard<std::mutex> lock(fr.m);
  if (!fr.loaded) {
    fr.rules = parse_rules(std::getenv("SHZ_FAULT_INJECT"));
    fr.loaded = true;
  }
  InjectedFault f;
  for (FaultRule& r : fr.rules) {
    if (r.spent || path.find(r.match) == std::string::npos) continue;
    if (r.seen++ < r.skip) continue;
    if (r.stop) {
      f.stop = true;
      r.spent = true;
    } else if (f.error == 0) {
      f.error = r.error;
    }
  }
  return f;
}

void reload_fault_injection() {
  FaultRules& fr = fault_rules();
  std::lock_guard<std::mutex> lock(fr.m);
  fr.rules = parse_rules(std::getenv("SHZ_FAULT_INJECT"));
  fr.loaded = true;
}

std::string atomic_temp_path(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

bool is_atomic_temp_name(const std::string& name) {
  const auto k = name.rfind(".tmp.");
  if (k == std::string::npos || k == 0 || k + 5 == name.size()) return false;
  return name.find_first_not_of("0123456789", k + 5) == std::string::npos;
}

void commit_atomic(const std::string& tmp, const std::string& path) {
  try {
    fsync_path(tmp, O_RDONLY);
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename to", path, errno);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  fsync_path(parent_dir(path), O_RDONLY | O_DIRECTORY);
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const InjectedFault fault = injected_fault(path);
  const std::string tmp = atomic_temp_path(path);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", tmp, errno);
  auto give_up = [&](const char* what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(what, path, e);
  };
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  const std::size_t half = bytes.size() / 2;
  bool halfway = fault.error == 0 && !fault.stop;
  while (left > 0 || !halfway) {
    if (!halfway && bytes.size() - left >= half) {
      halfway = true;
      if (fault.error) give_up("cannot write", fault.error);
      if (fault.stop) ::raise(SIGSTOP);
      continue;
    }
    const std::size_t chunk = halfway ? left : half - (bytes.size() - left);
    ssize_t n = ::write(fd, p, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up("cannot write", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) give_up("cannot fsync", errno);
  if (::close(fd) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    fail("cannot close", path, e);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    fail("cannot rename to", path, e);
  }
  fsync_path(parent_dir(path), O_RDONLY | O_DIRECTORY);
}

}  // namespace shz::io
