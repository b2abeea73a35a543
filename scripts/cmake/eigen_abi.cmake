# One Eigen memory layout for the project and the Ceres library it links (docs/testing.md,
# "Eigen and Ceres").
#
# Eigen's inline functions (the allocators behind every dynamic matrix, the alignment of
# fixed-size members) are compiled into both the project's objects and libceres; the linker keeps
# one copy of each. If the two were compiled with different Eigen alignment settings, memory that
# one side allocates is freed by the other side's code: Eigen's hand-made aligned allocator
# (malloc plus an offset) on one side, plain malloc on the other -> "free(): invalid pointer",
# or "attempting free on address which was not malloc()-ed" under AddressSanitizer. It happens
# as soon as the flags differ: -mavx (32-byte packets) on one side, or GCC's -fsanitize=address,
# under which Eigen stops trusting malloc's alignment.
#
# 1. The alignment libceres was built with is read from its code: no 256/512-bit vector
#    registers means 16 bytes (Debian builds for the x86-64 baseline), and at 16 bytes Eigen
#    allocates with plain malloc (glibc's malloc returns 16-byte aligned blocks on LP64).
# 2. A configure check compiles Eigen with this build's flags; when Eigen would derive other
#    settings, they are pinned to libceres' for every target (ADAPTUNE_EIGEN_ABI_DEFINITIONS,
#    adaptune_models' PUBLIC definitions, which the installed package carries too). An ordinary
#    build derives the same settings and gets no definitions.
# 3. identify/ceres_eigen_abi.cc asserts the result at compile time, so a mismatch cannot build.
# Include after scripts/cmake/sanitize.cmake (its flags take part in the check).

get_target_property(_ceres_location Ceres::ceres IMPORTED_LOCATION_RELEASE)
if(NOT _ceres_location)
  get_target_property(_ceres_location Ceres::ceres IMPORTED_LOCATION)
endif()

if(NOT DEFINED ADAPTUNE_CERES_EIGEN_ALIGN_BYTES OR
   NOT "${ADAPTUNE_CERES_EIGEN_ALIGN_CHECKED}" STREQUAL "${_ceres_location}")
  find_program(ADAPTUNE_OBJDUMP NAMES objdump REQUIRED)
  message(STATUS "Reading the vector width of ${_ceres_location}")
  # Pipelines: objdump's whole disassembly never enters CMake.
  execute_process(COMMAND ${ADAPTUNE_OBJDUMP} -d --no-show-raw-insn ${_ceres_location}
                  COMMAND grep -c -E "%zmm"
                  OUTPUT_VARIABLE _zmm OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${ADAPTUNE_OBJDUMP} -d --no-show-raw-insn ${_ceres_location}
                  COMMAND grep -c -E "%ymm"
                  OUTPUT_VARIABLE _ymm OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_zmm GREATER 0)
    set(_align 64)
  elseif(_ymm GREATER 0)
    set(_align 32)
  else()
    set(_align 16)
  endif()
  set(ADAPTUNE_CERES_EIGEN_ALIGN_BYTES ${_align} CACHE INTERNAL
      "Eigen alignment (bytes) of the Ceres library, from its vector registers")
  set(ADAPTUNE_CERES_EIGEN_ALIGN_CHECKED "${_ceres_location}" CACHE INTERNAL "")
endif()
if(ADAPTUNE_CERES_EIGEN_ALIGN_BYTES EQUAL 16)
  set(ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED 1)
else()
  set(ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED 0)
endif()

# What the identify/ceres_eigen_abi.cc assertions compare with.
set(ADAPTUNE_CERES_EIGEN_CHECK_DEFINITIONS
    ADAPTUNE_CERES_EIGEN_ALIGN_BYTES=${ADAPTUNE_CERES_EIGEN_ALIGN_BYTES}
    ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED=${ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED})

# Does Eigen, compiled with this build's flags, derive libceres' settings by itself?
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_eigen_flags ${_adaptune_sanitize_flags})
if(ADAPTUNE_BUILD_FUZZERS)
  list(APPEND _eigen_flags -fsanitize=fuzzer-no-link)
endif()
list(TRANSFORM ADAPTUNE_CERES_EIGEN_CHECK_DEFINITIONS PREPEND -D OUTPUT_VARIABLE _check_defs)
set(_eigen_check_key "${CMAKE_CXX_COMPILER};${CMAKE_CXX_FLAGS};${_eigen_flags};${_check_defs}")
if(NOT "${ADAPTUNE_EIGEN_DEFAULTS_KEY}" STREQUAL "${_eigen_check_key}")
  try_compile(_eigen_defaults_match ${CMAKE_BINARY_DIR}/eigen_abi_check
              SOURCES ${CMAKE_CURRENT_LIST_DIR}/eigen_abi_check.cc
              CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${_eigen_include}"
              COMPILE_DEFINITIONS ${_eigen_flags} ${_check_defs}
              LINK_OPTIONS ${_eigen_flags}
              CXX_STANDARD 20
              OUTPUT_VARIABLE _eigen_check_output)
  set(ADAPTUNE_EIGEN_DEFAULTS_MATCH ${_eigen_defaults_match} CACHE INTERNAL "")
  set(ADAPTUNE_EIGEN_DEFAULTS_KEY "${_eigen_check_key}" CACHE INTERNAL "")
endif()

if(ADAPTUNE_EIGEN_DEFAULTS_MATCH)
  set(ADAPTUNE_EIGEN_ABI_DEFINITIONS "")
  message(STATUS "Eigen settings: those of ${_ceres_location} "
                 "(${ADAPTUNE_CERES_EIGEN_ALIGN_BYTES}-byte alignment)")
else()
  set(ADAPTUNE_EIGEN_ABI_DEFINITIONS
      EIGEN_MAX_ALIGN_BYTES=${ADAPTUNE_CERES_EIGEN_ALIGN_BYTES}
      EIGEN_MAX_STATIC_ALIGN_BYTES=${ADAPTUNE_CERES_EIGEN_ALIGN_BYTES}
      EIGEN_MALLOC_ALREADY_ALIGNED=${ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED})
  message(STATUS "Eigen settings pinned to those of ${_ceres_location} (these flags would "
                 "change them): ${ADAPTUNE_EIGEN_ABI_DEFINITIONS}")
endif()
