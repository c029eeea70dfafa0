# CMake generated Testfile for 
# Source directory: /work/main/tests/fuzz
# Build directory: /work/main/build2/tests/fuzz
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[model_fuzz_short]=] "/work/main/build2/tests/fuzz/cs_fuzz_model" "-max_total_time=10" "-timeout=5" "-rss_limit_mb=1024" "-print_final_stats=1" "-artifact_prefix=/work/main/build2/tests/fuzz/model-" "/work/main/build2/tests/fuzz/model_corpus" "/work/main/tests/fuzz/model_seeds")
set_tests_properties([=[model_fuzz_short]=] PROPERTIES  TIMEOUT "120" _BACKTRACE_TRIPLES "/work/main/tests/fuzz/CMakeLists.txt;39;add_test;/work/main/tests/fuzz/CMakeLists.txt;0;")
add_test([=[csv_fuzz_short]=] "/work/main/build2/tests/fuzz/cs_fuzz_csv" "-max_total_time=10" "-timeout=5" "-rss_limit_mb=1024" "-print_final_stats=1" "-artifact_prefix=/work/main/build2/tests/fuzz/csv-" "/work/main/build2/tests/fuzz/csv_corpus" "/work/main/tests/fuzz/csv_seeds")
set_tests_properties([=[csv_fuzz_short]=] PROPERTIES  TIMEOUT "120" _BACKTRACE_TRIPLES "/work/main/tests/fuzz/CMakeLists.txt;39;add_test;/work/main/tests/fuzz/CMakeLists.txt;0;")
