# CMake generated Testfile for 
# Source directory: /work/main/tests/dynamics
# Build directory: /work/main/build2/tests/dynamics
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[dyn_steady]=] "/work/main/build2/tests/dynamics/dyn_steady")
set_tests_properties([=[dyn_steady]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_planar]=] "/work/main/build2/tests/dynamics/dyn_planar")
set_tests_properties([=[dyn_planar]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_wind]=] "/work/main/build2/tests/dynamics/dyn_wind")
set_tests_properties([=[dyn_wind]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_torque_free]=] "/work/main/build2/tests/dynamics/dyn_torque_free")
set_tests_properties([=[dyn_torque_free]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_step]=] "/work/main/build2/tests/dynamics/dyn_step")
set_tests_properties([=[dyn_step]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_dryden]=] "/work/main/build2/tests/dynamics/dyn_dryden")
set_tests_properties([=[dyn_dryden]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_golden]=] "/work/main/build2/tests/dynamics/dyn_golden")
set_tests_properties([=[dyn_golden]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_mission]=] "/work/main/build2/tests/dynamics/dyn_mission")
set_tests_properties([=[dyn_mission]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_aero]=] "/work/main/build2/tests/dynamics/dyn_aero")
set_tests_properties([=[dyn_aero]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
add_test([=[dyn_rows]=] "/work/main/build2/tests/dynamics/dyn_rows")
set_tests_properties([=[dyn_rows]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/dynamics/CMakeLists.txt;7;add_test;/work/main/tests/dynamics/CMakeLists.txt;0;")
