cmake_minimum_required(VERSION 3.20)
project(shearzone VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 without -ffast-math: bit-reproducibility across thread counts and
# checkpoint/resume needs IEEE semantics (no reassociation).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(SHZ_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(SHZ_FUZZ "Build the libFuzzer config-loader target (needs clang)" OFF)
option(SHZ_NATIVE "Tune for the build machine (-march=native)" OFF)
if(SHZ_NATIVE)
  add_compile_options(-march=native)
endif()
if(SHZ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# MPI (docs/mpi.md): one cell over several ranks when found; without it the
# parallel layer builds its one-rank version and everything runs as before.
find_package(MPI COMPONENTS CXX)

include_directories(${CMAKE_BINARY_DIR}/generated)

# One static library per architectural layer; a layer links only the layers
# below it (see docs/architecture.md).
function(shz_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(shz_${name} STATIC ${srcs})
    target_include_directories(shz_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(shz_${name} PUBLIC ${L_DEPS})
  else()
    add_library(shz_${name} INTERFACE)
    target_include_directories(shz_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(shz_${name} INTERFACE ${L_DEPS})
  endif()
endfunction()

# The pair kernels (and the neighbour search's candidate test) for wide SIMD
# units: each file alone gets its instruction
# set, and every kernel file -ffp-contract=off, so that all widths round
# alike (src/core/simd_pack.hpp); the engine picks one at run time.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/engine/pair_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/engine/pair_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/engine/candidate_filter_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/engine/candidate_filter_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
add_compile_options(-ffp-contract=off)

shz_layer(core DEPS OpenMP::OpenMP_CXX)
shz_layer(contact DEPS shz_core)
shz_layer(geometry DEPS shz_contact)
shz_layer(engine DEPS shz_geometry)
# The ranks' decomposition, halo and migration (src/parallel/), the only
# layer that calls MPI; the engine reaches it through engine/rank_domain.hpp.
if(MPI_CXX_FOUND)
  shz_layer(parallel DEPS shz_engine MPI::MPI_CXX)
  target_compile_definitions(shz_parallel PRIVATE SHZ_HAVE_MPI=1)
else()
  shz_layer(parallel DEPS shz_engine)
endif()
shz_layer(setup DEPS shz_parallel)
shz_layer(analysis DEPS shz_setup GSL::gsl)
shz_layer(io DEPS shz_analysis PkgConfig::TOMLPP nlohmann_json::nlohmann_json hdf5::hdf5)
shz_layer(run DEPS shz_io)
find_package(ZLIB REQUIRED)  # the study archive gzips the fields (src/study/archive.cpp)
shz_layer(study DEPS shz_run ZLIB::ZLIB)
shz_layer(cli DEPS shz_study CLI11::CLI11)
# The source's commit, for --version, bench beds and run results
# (src/io/source_version.hpp); refreshed at every build.
add_custom_target(shz_source_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
                          -DOUT=${CMAKE_BINARY_DIR}/generated/source_version_generated.hpp
                          -P ${CMAKE_SOURCE_DIR}/cmake/source_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/source_version_generated.hpp
                  COMMENT "source version")
add_dependencies(shz_io shz_source_version)
# Where io::script_path finds scripts/ (src/io/python_script.hpp).
target_compile_definitions(shz_io PRIVATE SHZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The quick preset is embedded so `shearzone run` works from any directory.
file(READ ${CMAKE_SOURCE_DIR}/configs/quick.toml SHZ_QUICK_TOML)
configure_file(${CMAKE_SOURCE_DIR}/src/io/embedded_presets.hpp.in
               ${CMAKE_BINARY_DIR}/generated/embedded_presets.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/quick.toml)

add_executable(shearzone ${CMAKE_SOURCE_DIR}/src/main.cpp)
target_link_libraries(shearzone PRIVATE shz_cli)
set_target_properties(shearzone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python package's extension module (python/, docs/python.md).
include(${CMAKE_SOURCE_DIR}/python/shearzone.cmake)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
# The packs' generic paths for W = 4 and 8 are tested in a baseline
# translation unit, where GCC notes each wide vector argument's ABI.
set_source_files_properties(${CMAKE_SOURCE_DIR}/tests/core/test_simd_pack.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
# One test executable per layer so a layer's tests build on their own.
foreach(layer core contact geometry engine parallel setup analysis io run study cli)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${layer}/*.cpp)
  if(tsrcs)
    add_executable(test_${layer} ${tsrcs})
    target_link_libraries(test_${layer} PRIVATE shz_${layer} GTest::gtest_main)
    target_compile_definitions(test_${layer} PRIVATE
      SHZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SHZ_BINARY="$<TARGET_FILE:shearzone>")
    if(layer STREQUAL "cli" OR layer STREQUAL "study")
      add_dependencies(test_${layer} shearzone)  # end-to-end tests run the binary
    endif()
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# bench/compare_targets.py (issue #6's verdicts on a bench/compare.sh run),
# on made-up runs.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME bench.compare_targets
         COMMAND ${Python3_EXECUTABLE} -W error ${CMAKE_SOURCE_DIR}/tests/bench/test_compare_targets.py)
# bench/mpi_scaling_model.py (docs/performance.md) against hand values.
add_test(NAME bench.mpi_scaling_model
         COMMAND ${Python3_EXECUTABLE} -W error ${CMAKE_SOURCE_DIR}/tests/bench/test_mpi_scaling_model.py)
# MPI runs of the tiny cell against one process (docs/mpi.md): the digest
# on 1-4 ranks, resume across rank counts, SIGTERM to mpirun, a killed
# rank, radial bands, rebalancing. Run one at a
# time: each starts up to 4 ranks. Not in the sanitizer build: mpirun'd
# processes under ASan were not tried.
if(MPI_CXX_FOUND AND NOT SHZ_SANITIZE)
  set(shz_mpi_runs ${Python3_EXECUTABLE} -W error ${CMAKE_SOURCE_DIR}/tests/parallel/mpi_runs.py
      --binary $<TARGET_FILE:shearzone> --mpirun ${MPIEXEC_EXECUTABLE})
  add_test(NAME parallel.mpi_digests_1_2 COMMAND ${shz_mpi_runs} --case digests --layouts 1x1,2x1)
  add_test(NAME parallel.mpi_digests_3_4 COMMAND ${shz_mpi_runs} --case digests --layouts 3x1,4x1)
  add_test(NAME parallel.mpi_digests_2x2 COMMAND ${shz_mpi_runs} --case digests --layouts 2x2)
  add_test(NAME parallel.mpi_digests_x2 COMMAND ${shz_mpi_runs} --case digests --layouts 1x2,3x2,4x2)
  add_test(NAME parallel.mpi_resume COMMAND ${shz_mpi_runs} --case resume)
  add_test(NAME parallel.mpi_signal COMMAND ${shz_mpi_runs} --case signal)
  add_test(NAME parallel.mpi_die COMMAND ${shz_mpi_runs} --case die)
  add_test(NAME parallel.mpi_study COMMAND ${shz_mpi_runs} --case study)
  add_test(NAME parallel.mpi_bench COMMAND ${shz_mpi_runs} --case bench)
  add_test(NAME parallel.mpi_pvtu COMMAND ${shz_mpi_runs} --case pvtu)
  add_test(NAME parallel.mpi_cut COMMAND ${shz_mpi_runs} --case cut)
  add_test(NAME parallel.mpi_rebalance COMMAND ${shz_mpi_runs} --case rebalance)
  # The building blocks with real messages (tests/parallel/mpi/).
  add_executable(mpi_domain_check ${CMAKE_SOURCE_DIR}/tests/parallel/mpi/domain_check.cpp)
  target_link_libraries(mpi_domain_check PRIVATE shz_parallel GTest::gtest)
  foreach(np 2 3 4)
    add_test(NAME parallel.mpi_domain_${np}
             COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     OMPI_MCA_mpi_yield_when_idle=1 OMP_NUM_THREADS=1
                     ${MPIEXEC_EXECUTABLE} --oversubscribe --bind-to none -np ${np} $<TARGET_FILE:mpi_domain_check>)
    set_tests_properties(parallel.mpi_domain_${np} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  endforeach()
  set_tests_properties(parallel.mpi_digests_1_2 parallel.mpi_digests_3_4 parallel.mpi_digests_2x2 parallel.mpi_digests_x2
                       parallel.mpi_resume parallel.mpi_signal parallel.mpi_die parallel.mpi_study
                       parallel.mpi_bench parallel.mpi_pvtu parallel.mpi_cut parallel.mpi_rebalance
                       PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
# scripts/protocol_report.py (docs/RESULTS.md's tables and figures) on made-up
# archives; Debian's python3, where numpy, matplotlib and pytest are installed.
add_test(NAME scripts.protocol_report
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/scripts/test_protocol_report.py)
set_tests_properties(scripts.protocol_report PROPERTIES TIMEOUT 600)
# Five SIGKILLs and resumes, then bit-identity (issue 31), at its small size;
# the full one (lambda 10) is the documented command in docs/running.md.
# "Slow": the ASan suite skips it.
add_test(NAME scripts.soak_resume_Slow_small
         COMMAND ${Python3_EXECUTABLE} -W error ${CMAKE_SOURCE_DIR}/scripts/soak_resume.py
                 --binary $<TARGET_FILE:shearzone> --small)
set_tests_properties(scripts.soak_resume_Slow_small PROPERTIES TIMEOUT 600)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB bsrcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  foreach(b ${bsrcs})
    get_filename_component(bn ${b} NAME_WE)
    add_executable(${bn} ${b})
    target_link_libraries(${bn} PRIVATE shz_cli benchmark::benchmark)
  endforeach()
endif()

if(SHZ_FUZZ)
  # The config sources are compiled into the target itself rather than linked
  # from shz_io: libFuzzer needs their coverage instrumentation to steer, and
  # the fuzz build then does not depend on the state of the other layers.
  file(GLOB fuzz_config_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/io/config_*.cpp)
  add_executable(fuzz_config ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_config.cpp
                 ${fuzz_config_srcs} ${CMAKE_SOURCE_DIR}/src/io/units.cpp)
  target_include_directories(fuzz_config PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(fuzz_config PRIVATE -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_config PRIVATE PkgConfig::TOMLPP)
  # Compile-only check that the third-party headers the io layer uses build
  # with this compiler (clang) too.
  add_library(fuzz_header_check OBJECT ${CMAKE_SOURCE_DIR}/tests/fuzz/header_check.cpp)
  target_link_libraries(fuzz_header_check PRIVATE PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
  add_dependencies(fuzz_config fuzz_header_check)
endif()
