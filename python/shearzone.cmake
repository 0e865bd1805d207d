# The Python package's extension module shearzone._core (python/src), built
# when Debian's pybind11-dev is there. Included from the top-level
# CMakeLists.txt (not add_subdirectory) so that the per-file SIMD flags set
# there apply to the module's copies of the sources too.
#
# The module links its own position-independent build of src/ rather than
# the shz_* static libraries: those are compiled as for an executable, and
# compiling them -fPIC for everybody would change the code of the binary
# that the benchmarks time. Same sources, same flags otherwise (-O3,
# -ffp-contract=off), so the module's trajectories are bit-identical to the
# CLI's (tested in python/tests/test_bindings.py).
#
# Output: ${CMAKE_BINARY_DIR}/python/shearzone/_core*.so, which
# python/shearzone/__init__.py finds (docs/python.md).
option(SHZ_PYTHON "Build the Python extension module shearzone._core (needs pybind11-dev)" ON)
if(SHZ_PYTHON AND NOT SHZ_SANITIZE AND NOT SHZ_FUZZ)
  # Debian's interpreter, which has the python3-* packages the package uses
  # (a pyenv python3 first on PATH would give a module it cannot import).
  if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for shearzone._core")
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    # src/parallel/ is compiled here without SHZ_HAVE_MPI: the module is
    # one process (docs/mpi.md).
    file(GLOB shz_py_engine_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*/*.cpp)
    file(GLOB shz_py_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/src/*.cpp)
    # NO_EXTRAS: no link-time optimisation (minutes on a 2-core machine, and
    # a different inlining than the CLI's build).
    pybind11_add_module(shearzone_python MODULE NO_EXTRAS ${shz_py_srcs} ${shz_py_engine_srcs})
    set_target_properties(shearzone_python PROPERTIES
      OUTPUT_NAME _core
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/shearzone
      POSITION_INDEPENDENT_CODE ON)
    target_include_directories(shearzone_python PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/python/src)
    target_compile_definitions(shearzone_python PRIVATE SHZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    # -fPIC would let every global function be interposed, which stops GCC
    # inlining them; the module's own copy needs no interposition.
    target_compile_options(shearzone_python PRIVATE -fno-semantic-interposition)
    target_link_libraries(shearzone_python PRIVATE OpenMP::OpenMP_CXX GSL::gsl hdf5::hdf5 PkgConfig::TOMLPP
                          nlohmann_json::nlohmann_json CLI11::CLI11 ZLIB::ZLIB)
    add_dependencies(shearzone_python shz_source_version)
    message(STATUS "shearzone._core: building the Python module with ${PYTHON_EXECUTABLE}")
  else()
    message(STATUS "shearzone._core: pybind11 not found (Debian: pybind11-dev); Python bindings not built")
  endif()
endif()
