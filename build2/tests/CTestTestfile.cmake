# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build2/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[test_model]=] "/work/main/build2/tests/test_model")
set_tests_properties([=[test_model]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;7;add_test;/work/main/tests/CMakeLists.txt;12;cs_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_atmosphere]=] "/work/main/build2/tests/test_atmosphere")
set_tests_properties([=[test_atmosphere]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;7;add_test;/work/main/tests/CMakeLists.txt;13;cs_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_twodof]=] "/work/main/build2/tests/test_twodof")
set_tests_properties([=[test_twodof]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;7;add_test;/work/main/tests/CMakeLists.txt;14;cs_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_design]=] "/work/main/build2/tests/test_design")
set_tests_properties([=[test_design]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;7;add_test;/work/main/tests/CMakeLists.txt;15;cs_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_param_sweep]=] "/work/main/build2/tests/test_param_sweep")
set_tests_properties([=[test_param_sweep]=] PROPERTIES  TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;19;add_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_model_cli]=] "/work/main/tests/test_model_cli.sh" "/work/main/build2/chutesim")
set_tests_properties([=[test_model_cli]=] PROPERTIES  TIMEOUT "600" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;21;add_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_cli]=] "/work/main/tests/test_cli.sh" "/work/main/build2/chutesim")
set_tests_properties([=[test_cli]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;23;add_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_cli_robust]=] "/work/main/tests/test_cli_robust.sh" "/work/main/build2/chutesim")
set_tests_properties([=[test_cli_robust]=] PROPERTIES  WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;25;add_test;/work/main/tests/CMakeLists.txt;0;")
add_test([=[test_outdir]=] "/work/main/build2/tests/test_outdir")
set_tests_properties([=[test_outdir]=] PROPERTIES  ENVIRONMENT "CHUTESIM=/work/main/build2/chutesim" WORKING_DIRECTORY "/work/main" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;7;add_test;/work/main/tests/CMakeLists.txt;36;cs_test;/work/main/tests/CMakeLists.txt;0;")
subdirs("dynamics")
subdirs("firmware")
subdirs("multibody")
subdirs("fwlink")
subdirs("render")
subdirs("scenarios")
subdirs("mission")
subdirs("batch")
subdirs("fuzz")
subdirs("vehicle")
