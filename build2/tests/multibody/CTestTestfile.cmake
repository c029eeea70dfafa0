# CMake generated Testfile for 
# Source directory: /work/main/tests/multibody
# Build directory: /work/main/build2/tests/multibody
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[mb_validation]=] "/work/main/build2/tests/multibody/test_multibody")
set_tests_properties([=[mb_validation]=] PROPERTIES  TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/multibody/CMakeLists.txt;4;add_test;/work/main/tests/multibody/CMakeLists.txt;0;")
add_test([=[mb_mission]=] "/work/main/build2/tests/multibody/test_mb_mission")
set_tests_properties([=[mb_mission]=] PROPERTIES  TIMEOUT "900" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/multibody/CMakeLists.txt;8;add_test;/work/main/tests/multibody/CMakeLists.txt;0;")
add_test([=[mb_effort]=] "/work/main/build2/tests/multibody/test_mb_effort")
set_tests_properties([=[mb_effort]=] PROPERTIES  TIMEOUT "1800" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/multibody/CMakeLists.txt;12;add_test;/work/main/tests/multibody/CMakeLists.txt;0;")
