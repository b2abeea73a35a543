// The configure check of scripts/cmake/eigen_abi.cmake: compiles when Eigen, with the build's
// flags and no further definitions, derives the settings of libceres.
#include <Eigen/Core>

static_assert(EIGEN_MAX_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES);
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES);
static_assert(EIGEN_DEFAULT_ALIGN_BYTES == ADAPTUNE_CERES_EIGEN_ALIGN_BYTES);
static_assert(EIGEN_MALLOC_ALREADY_ALIGNED == ADAPTUNE_CERES_EIGEN_MALLOC_ALIGNED);

int main() { return 0; }
