add_executable(test_mission test_mission.c)
target_link_libraries(test_mission PRIVATE cs_mission PkgConfig::CMOCKA m)
add_test(NAME mission_runner COMMAND test_mission)
set_tests_properties(mission_runner PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)

add_executable(test_verdict test_verdict.c)
target_link_libraries(test_verdict PRIVATE cs_mission PkgConfig::CMOCKA m)
add_test(NAME mission_verdict COMMAND test_verdict)
set_tests_properties(mission_verdict PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)
