# CMake generated Testfile for 
# Source directory: /work/main/tests/mission
# Build directory: /work/main/build2/tests/mission
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[mission_runner]=] "/work/main/build2/tests/mission/test_mission")
set_tests_properties([=[mission_runner]=] PROPERTIES  TIMEOUT "300" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/mission/CMakeLists.txt;3;add_test;/work/main/tests/mission/CMakeLists.txt;0;")
add_test([=[mission_verdict]=] "/work/main/build2/tests/mission/test_verdict")
set_tests_properties([=[mission_verdict]=] PROPERTIES  TIMEOUT "300" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/mission/CMakeLists.txt;8;add_test;/work/main/tests/mission/CMakeLists.txt;0;")
