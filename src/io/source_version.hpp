#pragma once
// Which source this binary was built from: `git describe --always --dirty`
// of the source tree at build time (cmake/source_version.cmake), e.g.
// "f0582d9d4c2a" or "f0582d9d4c2a-dirty"; "unknown" outside a git checkout.
// Recorded with bench beds and run results, so that a digest or a timing can
// be traced to the code that made it.
#include <string>

namespace shz::io {

const char* source_version();

// What a file records when the build that wrote it recorded no source
// version (bench beds and checkpoints from before it was recorded).
inline constexpr const char* kUnrecordedSource = "unrecorded";

// The build named by a recorded source version, for messages: "source V",
// or "a build that recorded no source version" for kUnrecordedSource.
inline std::string source_phrase(const std::string& recorded) {
  return recorded == kUnrecordedSource ? std::string("a build that recorded no source version") : "source " + recorded;
}

}  // namespace shz::io
