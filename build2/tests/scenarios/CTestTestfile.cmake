# CMake generated Testfile for 
# Source directory: /work/main/tests/scenarios
# Build directory: /work/main/build2/tests/scenarios
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[scen_nominal]=] "/work/main/build2/tests/scenarios/scen_nominal")
set_tests_properties([=[scen_nominal]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim;CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/scenarios/CMakeLists.txt;8;add_test;/work/main/tests/scenarios/CMakeLists.txt;14;scen_test;/work/main/tests/scenarios/CMakeLists.txt;0;")
add_test([=[scen_sil_pil]=] "/work/main/build2/tests/scenarios/scen_sil_pil")
set_tests_properties([=[scen_sil_pil]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim;CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/scenarios/CMakeLists.txt;8;add_test;/work/main/tests/scenarios/CMakeLists.txt;17;scen_test;/work/main/tests/scenarios/CMakeLists.txt;0;")
add_test([=[scen_cli]=] "/work/main/build2/tests/scenarios/scen_cli")
set_tests_properties([=[scen_cli]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim;CHUTESIM_FW_ELF=/work/main/build2/firmware/recovery.elf" TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/scenarios/CMakeLists.txt;8;add_test;/work/main/tests/scenarios/CMakeLists.txt;18;scen_test;/work/main/tests/scenarios/CMakeLists.txt;0;")
