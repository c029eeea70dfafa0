# CMake generated Testfile for 
# Source directory: /work/main/tests/firmware
# Build directory: /work/main/build2/tests/firmware
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[fw_nmea]=] "/work/main/build2/tests/firmware/test_fw_nmea")
set_tests_properties([=[fw_nmea]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;17;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_triggers]=] "/work/main/build2/tests/firmware/test_fw_triggers")
set_tests_properties([=[fw_triggers]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;17;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_scenarios]=] "/work/main/build2/tests/firmware/test_fw_scenarios")
set_tests_properties([=[fw_scenarios]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;17;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_params]=] "/work/main/build2/tests/firmware/test_fw_params")
set_tests_properties([=[fw_params]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;17;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_flight]=] "/work/main/build2/tests/firmware/test_fw_flight")
set_tests_properties([=[fw_flight]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;17;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_avr_size]=] "sh" "/work/main/tests/firmware/check_avr_size.sh" "/usr/bin/avr-size" "/work/main/build2/firmware/recovery.elf" "24576" "1024")
set_tests_properties([=[fw_avr_size]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;25;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_fuzz_short]=] "/work/main/build2/tests/firmware/fw_fuzz_nmea" "-max_total_time=15" "-timeout=5" "-rss_limit_mb=1024" "-print_final_stats=1" "-artifact_prefix=/work/main/build2/tests/firmware/" "/work/main/build2/tests/firmware/fuzz_corpus" "/work/main/tests/firmware/fuzz_seeds")
set_tests_properties([=[fw_fuzz_short]=] PROPERTIES  TIMEOUT "120" _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;60;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_pil_smoke]=] "/work/main/build2/tests/firmware/test_fw_pil" "/work/main/build2/firmware/recovery.elf")
set_tests_properties([=[fw_pil_smoke]=] PROPERTIES  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" TIMEOUT "400" _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;78;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_arduino_pil]=] "/work/main/build2/tests/firmware/test_fw_pil" "/work/main/build2/firmware/arduino/build/recovery.ino.elf" "arduino")
set_tests_properties([=[fw_arduino_pil]=] PROPERTIES  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" TIMEOUT "400" _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;84;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_arduino_size]=] "sh" "/work/main/tests/firmware/check_avr_size.sh" "/usr/bin/avr-size" "/work/main/build2/firmware/arduino/build/recovery.ino.elf" "30720" "2048")
set_tests_properties([=[fw_arduino_size]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;86;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
add_test([=[fw_arduino_core_fresh]=] "/usr/bin/cmake" "-P" "/work/main/build2/firmware/check_arduino_core.cmake")
set_tests_properties([=[fw_arduino_core_fresh]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/firmware/CMakeLists.txt;98;add_test;/work/main/tests/firmware/CMakeLists.txt;0;")
