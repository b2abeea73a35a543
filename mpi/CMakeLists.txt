# mpi/: the MPI executor of design evaluations (mpi_executor.h). Only this library includes
# <mpi.h>; the command line links it when built with ADAPTUNE_MPI.
add_library(adaptune_mpi STATIC mpi_executor.cc)
target_include_directories(adaptune_mpi PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_mpi PUBLIC adaptune_design PRIVATE MPI::MPI_CXX)
