pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# one cmocka executable per module; tests run from the source root so model paths resolve
function(cs_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN} PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       ENVIRONMENT "CHUTESIM=${CMAKE_BINARY_DIR}/chutesim")
endfunction()

cs_test(test_model cs_model)
cs_test(test_atmosphere cs_physics)
cs_test(test_twodof cs_physics)
cs_test(test_design cs_physics)
add_test(NAME test_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh ${CMAKE_BINARY_DIR}/chutesim)
set_tests_properties(test_cli PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME test_cli_robust COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_robust.sh ${CMAKE_BINARY_DIR}/chutesim)
set_tests_properties(test_cli_robust PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

add_subdirectory(dynamics)
add_subdirectory(firmware)
add_subdirectory(multibody)
add_subdirectory(fwlink)
add_subdirectory(render)

add_subdirectory(scenarios)
add_subdirectory(mission)
cs_test(test_outdir cs_output)
