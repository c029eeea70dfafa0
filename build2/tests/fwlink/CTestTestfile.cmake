# CMake generated Testfile for 
# Source directory: /work/main/tests/fwlink
# Build directory: /work/main/build2/tests/fwlink
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[fwl_nmea]=] "/work/main/build2/tests/fwlink/fwl_nmea")
set_tests_properties([=[fwl_nmea]=] PROPERTIES  ENVIRONMENT "CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/fwlink/CMakeLists.txt;17;add_test;/work/main/tests/fwlink/CMakeLists.txt;22;fwl_test;/work/main/tests/fwlink/CMakeLists.txt;0;")
add_test([=[fwl_sensors]=] "/work/main/build2/tests/fwlink/fwl_sensors")
set_tests_properties([=[fwl_sensors]=] PROPERTIES  ENVIRONMENT "CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/fwlink/CMakeLists.txt;17;add_test;/work/main/tests/fwlink/CMakeLists.txt;23;fwl_test;/work/main/tests/fwlink/CMakeLists.txt;0;")
add_test([=[fwl_sil]=] "/work/main/build2/tests/fwlink/fwl_sil")
set_tests_properties([=[fwl_sil]=] PROPERTIES  ENVIRONMENT "CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/fwlink/CMakeLists.txt;17;add_test;/work/main/tests/fwlink/CMakeLists.txt;24;fwl_test;/work/main/tests/fwlink/CMakeLists.txt;0;")
add_test([=[fwl_pil]=] "/work/main/build2/tests/fwlink/fwl_pil")
set_tests_properties([=[fwl_pil]=] PROPERTIES  ENVIRONMENT "CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" TIMEOUT "300" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/fwlink/CMakeLists.txt;17;add_test;/work/main/tests/fwlink/CMakeLists.txt;26;fwl_test;/work/main/tests/fwlink/CMakeLists.txt;0;")
