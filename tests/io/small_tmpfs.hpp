#pragma once
// A small tmpfs of its own for a test, to fill up: the real "No space left
// on device". Mounting needs root (CAP_SYS_ADMIN); where it is refused the
// test skips, saying why (fault_injection tests cover the same paths there).
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

namespace shz::test {

class SmallTmpfs {
 public:
  // Mounts a tmpfs of `bytes` (rounded up to pages) at a fresh directory.
  explicit SmallTmpfs(std::size_t bytes) {
    std::random_device rd;
    dir_ = (std::filesystem::temp_directory_path() /
            ("shz_tmpfs_" + std::to_string(::getpid()) + "_" + std::to_string(rd())))
               .string();
    std::filesystem::create_directories(dir_);
    const std::string opts = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs (") + std::strerror(errno) + "; needs root)";
      std::filesystem::remove(dir_);
    }
  }
  ~SmallTmpfs() {
    if (!mounted_) return;
    ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why_not() const { return why_; }
  const std::string& dir() const { return dir_; }
  std::string operator/(const std::string& n) const { return dir_ + "/" + n; }

  // Changes the size (mount -o remount,size=...); false if refused.
  bool resize(std::size_t bytes) {
    const std::string opts = "size=" + std::to_string(bytes);
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT, opts.c_str()) == 0;
  }

  std::size_t free_bytes() const {
    struct statvfs s {};
    if (::statvfs(dir_.c_str(), &s) != 0) return 0;
    return static_cast<std::size_t>(s.f_bavail) * s.f_frsize;
  }
  std::size_t used_bytes() const {
    struct statvfs s {};
    if (::statvfs(dir_.c_str(), &s) != 0) return 0;
    return static_cast<std::size_t>(s.f_blocks - s.f_bfree) * s.f_frsize;
  }

  // Fills the filesystem to the last byte with `name`; returns its size.
  std::size_t fill(const std::string& name = "filler") {
    std::FILE* f = std::fopen((dir_ + "/" + name).c_str(), "ab");
    if (!f) return 0;
    std::setvbuf(f, nullptr, _IONBF, 0);
    static const std::string block(4096, 'x');
    std::size_t n = 0;
    for (std::size_t chunk : {std::size_t(4096), std::size_t(1)})
      while (std::fwrite(block.data(), 1, chunk, f) == chunk) n += chunk;
    std::fclose(f);
    return n;
  }
  void unfill(const std::string& name = "filler") { std::filesystem::remove(dir_ + "/" + name); }

 private:
  std::string dir_, why_;
  bool mounted_ = false;
};

}  // namespace shz::test
