cmake_minimum_required(VERSION 3.18)
project(whirl VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(WHIRL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WHIRL_FUZZ "Build the libFuzzer parser target (needs clang)" OFF)
option(WHIRL_TESTS "Build the test suite" ON)
option(WHIRL_BENCH "Build the benchmarks" ON)

add_compile_definitions(_POSIX_C_SOURCE=200809L)
add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wno-unused-parameter)
if(WHIRL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# SUNDIALS IDA (transient) with its dense and KLU sparse linear solvers.
foreach(lib sundials_ida sundials_nvecserial sundials_sunmatrixdense sundials_sunmatrixsparse
            sundials_sunlinsoldense sundials_sunlinsolklu)
  find_library(${lib}_LIB ${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBS ${${lib}_LIB})
endforeach()
find_library(KLU_LIB klu REQUIRED)
find_library(BTF_LIB btf REQUIRED)
find_library(COLAMD_LIB colamd REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_library(UMFPACK_LIB umfpack REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_library(AMD_LIB amd REQUIRED)
find_library(SSCONFIG_LIB suitesparseconfig REQUIRED)
find_path(SUITESPARSE_INCLUDE umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(LAPACK_LIB lapack REQUIRED)
find_library(BLAS_LIB blas REQUIRED)
find_library(M_LIB m REQUIRED)

# One library per product; sources are picked up per module so that adding a
# file to src/<module>/ needs no edit here.  The CLI lives in src/cli/.
file(GLOB WHIRL_LIB_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/model/*.c
  ${PROJECT_SOURCE_DIR}/src/fe/*.c
  ${PROJECT_SOURCE_DIR}/src/solve/*.c
  ${PROJECT_SOURCE_DIR}/src/physics/*.c
  ${PROJECT_SOURCE_DIR}/src/post/*.c)
add_library(whirl ${WHIRL_LIB_SOURCES})
target_include_directories(whirl
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE})
target_compile_definitions(whirl PRIVATE WHIRL_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(whirl
  PUBLIC PkgConfig::YAML PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::ARPACK PkgConfig::CAIRO PkgConfig::FFTW3 PkgConfig::MATIO OpenMP::OpenMP_C
         ${SUNDIALS_LIBS} ${KLU_LIB} ${BTF_LIB} ${COLAMD_LIB}
         ${UMFPACK_LIB} ${CHOLMOD_LIB} ${AMD_LIB} ${SSCONFIG_LIB} ${LAPACK_LIB} ${BLAS_LIB} ${M_LIB})

file(GLOB WHIRL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)
add_executable(whirl_cli ${WHIRL_CLI_SOURCES})
set_target_properties(whirl_cli PROPERTIES OUTPUT_NAME whirl)
target_include_directories(whirl_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(whirl_cli PRIVATE WHIRL_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(whirl_cli PRIVATE whirl)
# OpenMPI for `mpirun -n N whirl sweep` (src/cli/cmd_sweep.c); MPI is
# initialised only under mpirun, so plain runs never touch it.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_link_libraries(whirl_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(whirl_cli PRIVATE WHIRL_HAVE_MPI=1)
endif()

if(WHIRL_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WHIRL_BENCH)
  add_subdirectory(bench)
endif()
if(WHIRL_FUZZ)
  add_subdirectory(fuzz)
endif()
