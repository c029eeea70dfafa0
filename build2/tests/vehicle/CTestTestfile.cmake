# CMake generated Testfile for 
# Source directory: /work/main/tests/vehicle
# Build directory: /work/main/build2/tests/vehicle
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[veh_guidance]=] "/work/main/build2/tests/vehicle/veh_guidance")
set_tests_properties([=[veh_guidance]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/vehicle/CMakeLists.txt;8;add_test;/work/main/tests/vehicle/CMakeLists.txt;0;")
add_test([=[veh_failures]=] "/work/main/build2/tests/vehicle/veh_failures")
set_tests_properties([=[veh_failures]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/vehicle/CMakeLists.txt;8;add_test;/work/main/tests/vehicle/CMakeLists.txt;0;")
add_test([=[veh_scenario_table]=] "/work/main/build2/tests/vehicle/veh_scenario_table")
set_tests_properties([=[veh_scenario_table]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/vehicle/CMakeLists.txt;8;add_test;/work/main/tests/vehicle/CMakeLists.txt;0;")
add_test([=[veh_false_alarm_short]=] "/work/main/scripts/false_alarm.sh" "--hours" "0.1" "--flight-s" "120" "--firmware" "sil" "--chutesim" "/work/main/build2/chutesim")
set_tests_properties([=[veh_false_alarm_short]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/vehicle/CMakeLists.txt;16;add_test;/work/main/tests/vehicle/CMakeLists.txt;0;")
