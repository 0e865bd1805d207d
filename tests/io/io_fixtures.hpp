#pragma once
// Helpers of the io writers' tests: a temporary directory and file I/O.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace shz::iotest {

namespace fs = std::filesystem;

// A fresh directory under /tmp, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    std::random_device rd;
    p_ = fs::temp_directory_path() /
         ("shz_writers_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
          std::to_string(rd()));
    fs::create_directories(p_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(p_, ec);
  }
  std::string operator/(const std::string& n) const { return (p_ / n).string(); }
  const fs::path& path() const { return p_; }

 private:
  fs::path p_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary) << s;
}

inline bool has_temp_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace shz::iotest
