#pragma once
// Which source this binary was built from: `git describe --always --dirty`
// of the source tree at build time (cmake/source_version.cmake), e.g.
// "f0582d9d4c2a" or "f0582d9d4c2a-dirty"; "unknown" outside a git checkout.
// Recorded with bench beds and run results, so that a digest or a timing can
// be traced to the code that made it.
namespace shz::io {

const char* source_version();

}  // namespace shz::io
