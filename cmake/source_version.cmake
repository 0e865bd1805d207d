# Run at build time (cmake -P): writes OUT, a header defining
# SHZ_SOURCE_VERSION as `git describe --always --dirty` of the source tree
# SRC ("unknown" outside a git checkout or without git), and rewrites it only
# when that changes, so that only src/io/source_version.cpp recompiles after a
# commit. Why at build time rather than configure time: a build after a
# commit, without a new cmake run, must not report the previous commit.
execute_process(COMMAND git -C "${SRC}" describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE v OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR v STREQUAL "")
  set(v "unknown")
endif()
set(text "#pragma once\n#define SHZ_SOURCE_VERSION \"${v}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
