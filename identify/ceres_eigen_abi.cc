// Compile-time proof that this build's Eigen settings are those of the linked libceres
// (scripts/cmake/eigen_abi.cmake): Eigen's inline allocators and fixed-size layouts are shared
// between the project's objects and libceres, so any difference frees memory with the wrong
// allocator. This file is compiled with identify/'s flags, those of every Ceres call.
#include <ceres/ceres.h>

#include <Eigen/Core>

#if !defined(ADAPTUNE_CERES_EIGEN_ALIGN_BYTES) || !defined(ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED)
#error "the Eigen settings of libceres are missing (scripts/cmake/eigen_abi.cmake)"
#endif

static_assert(EIGEN_MAX_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES,
              "Eigen's EIGEN_MAX_ALIGN_BYTES differs from libceres' (compiler flags such as "
              "-mavx or -DEIGEN_MAX_ALIGN_BYTES)");
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES,
              "Eigen's EIGEN_MAX_STATIC_ALIGN_BYTES differs from libceres' (fixed-size members "
              "would be laid out differently)");
static_assert(EIGEN_DEFAULT_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES,
              "Eigen's heap alignment differs from libceres'");
static_assert(EIGEN_MALLOC_ALREADY_ALIGNED == ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED,
              "Eigen would allocate with a different allocator than libceres (plain malloc vs. "
              "its hand-made aligned allocator; e.g. GCC's -fsanitize=address changes it)");
