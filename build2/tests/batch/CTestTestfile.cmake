# CMake generated Testfile for 
# Source directory: /work/main/tests/batch
# Build directory: /work/main/build2/tests/batch
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[test_batch_stats]=] "/work/main/build2/tests/batch/test_batch_stats")
set_tests_properties([=[test_batch_stats]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/batch/CMakeLists.txt;7;add_test;/work/main/tests/batch/CMakeLists.txt;0;")
add_test([=[test_batch_cli]=] "/work/main/tests/batch/test_batch_cli.sh" "/work/main/build2/chutesim")
set_tests_properties([=[test_batch_cli]=] PROPERTIES  TIMEOUT "900" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/batch/CMakeLists.txt;10;add_test;/work/main/tests/batch/CMakeLists.txt;0;")
add_test([=[test_batch_mpi]=] "/work/main/tests/batch/test_batch_mpi.sh" "/work/main/build2/chutesim" "/work/main/build2/chutesim-mpi" "/usr/bin/mpiexec")
set_tests_properties([=[test_batch_mpi]=] PROPERTIES  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" TIMEOUT "900" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/batch/CMakeLists.txt;15;add_test;/work/main/tests/batch/CMakeLists.txt;0;")
