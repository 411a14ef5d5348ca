# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.18)
project(belt_sorter VERSION 0.1.0 DESCRIPTION "Optical belt sorter with predictive tracking" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SORTER_BUILD_PLUGIN "Build the LIGGGHTS launcher and fix styles (needs libliggghts-dev, MPI)" ON)
option(SORTER_BUILD_TESTS "Build the Catch2 tests" ON)
option(SORTER_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(SORTER_FUZZ "Build the fuzz harnesses with libFuzzer, ASan and UBSan (clang; scripts/fuzz)" OFF)
option(SORTER_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test --sanitize)" OFF)

if(SORTER_SANITIZE)
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SORTER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SORTER_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz does)")
  endif()
  # Every library the harnesses link is instrumented for coverage and checked by the sanitizers.
  add_compile_options(-g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()

# Our own targets get strict warnings; third-party headers (LIGGGHTS, Eigen) are included as SYSTEM.
function(sorter_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)

if(SORTER_BUILD_PLUGIN)
  # Debian's libliggghts-dev does not pull in mpi.h, and the C++ bindings are not wanted.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  # LIGGGHTS ships neither a CMake package nor a pkg-config file.
  find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATH_SUFFIXES liggghts
            DOC "Directory holding LIGGGHTS' lammps.h (Debian: /usr/include/liggghts)")
  find_library(LIGGGHTS_LIBRARY liggghts DOC "LIGGGHTS shared library (Debian: libliggghts.so)")
  if(NOT LIGGGHTS_INCLUDE_DIR OR NOT LIGGGHTS_LIBRARY)
    message(FATAL_ERROR "LIGGGHTS not found (lammps.h: ${LIGGGHTS_INCLUDE_DIR}, library: ${LIGGGHTS_LIBRARY}). "
                        "Install Debian's liggghts and libliggghts-dev (scripts/setup does), "
                        "or configure with -DSORTER_BUILD_PLUGIN=OFF to build the tracker alone.")
  endif()
  add_library(LIGGGHTS::LIGGGHTS UNKNOWN IMPORTED)
  set_target_properties(LIGGGHTS::LIGGGHTS PROPERTIES
    IMPORTED_LOCATION "${LIGGGHTS_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${LIGGGHTS_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX"
    INTERFACE_LINK_LIBRARIES MPI::MPI_CXX)
endif()

add_subdirectory(tracker)
if(SORTER_BUILD_PLUGIN AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts-plugin/CMakeLists.txt)
  add_subdirectory(liggghts-plugin)
endif()

# build/bin holds the project's programs by name, for the scripts (scripts/sorter_cases/programs.py)
# and for a user's PATH: `. build/sorter-env.sh` puts build/bin and scripts/ on it.
set(sorter_programs sorter-tracker)
foreach(optional sorter-liggghts sorter-bench-tracker sorter-bench-drag)
  if(TARGET ${optional})
    list(APPEND sorter_programs ${optional})
  endif()
endforeach()
set(link_commands)
foreach(program IN LISTS sorter_programs)
  list(APPEND link_commands COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:${program}>
       ${CMAKE_BINARY_DIR}/bin/${program})
endforeach()
add_custom_target(sorter-programs ALL COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bin
                  ${link_commands} VERBATIM)
add_dependencies(sorter-programs ${sorter_programs})
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/sorter-env.sh @ONLY CONTENT [=[
# Written by CMake: `. @CMAKE_BINARY_DIR@/sorter-env.sh` calls the project's programs and scripts by name.
export PATH="@CMAKE_BINARY_DIR@/bin:@CMAKE_SOURCE_DIR@/scripts:$PATH"
export SORTER_BUILD_DIR="@CMAKE_BINARY_DIR@"
]=])

if(SORTER_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(SORTER_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  add_subdirectory(tests)
endif()
