# chutesim-mpi: montecarlo and sweep with the samples split over MPI ranks (the only code
# that includes mpi.h). Built when Open MPI (or another MPI) is found.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND AND TARGET cs_batch)
  add_executable(chutesim-mpi chutesim_mpi.c)
  set_target_properties(chutesim-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_link_libraries(chutesim-mpi PRIVATE cs_batch MPI::MPI_C)
  set(CHUTESIM_HAVE_MPI ON CACHE INTERNAL "chutesim-mpi is built")
  find_program(CHUTESIM_MPIEXEC NAMES mpiexec mpirun)
else()
  message(STATUS "MPI not found: chutesim-mpi is not built")
  set(CHUTESIM_HAVE_MPI OFF CACHE INTERNAL "chutesim-mpi is built")
endif()
