# Scenario matrix tests (scen_*): SIL vs PIL decisions, hours of nominal flight without a false
# deployment, the scenarios CLI. Run from the source root (models/slybird.ini).
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

function(scen_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN} PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       ENVIRONMENT "CHUTESIM=${CMAKE_BINARY_DIR}/chutesim;CHUTESIM_FW_ELF=${REC_AVR_ELF}"
                       TIMEOUT 600)
endfunction()

scen_test(scen_nominal cs_mission cs_dynamics cs_physics cs_output cs_model)
if(REC_AVR_BUILT)
  # run the whole matrix with SIL and with PIL through the CLI and compare the decisions
  scen_test(scen_sil_pil PkgConfig::CJSON)
  scen_test(scen_cli PkgConfig::CJSON)
  # issue 15: ground handling and after landing (tests/fixtures/ground.scenarios), SIL and PIL
  scen_test(scen_ground PkgConfig::CJSON)
  # the whole matrix in PIL: 43 rows, ~1800 s of CPU under simavr (the after-landing row's
  # 10 min on the ground ~130 s of it), 2 rows at a time
  set_tests_properties(scen_sil_pil PROPERTIES TIMEOUT 1500)
  foreach(t scen_sil_pil scen_cli scen_ground)
    add_dependencies(${t} chutesim)
    if(TARGET recovery_avr)
      add_dependencies(${t} recovery_avr)
    endif()
  endforeach()
endif()
cs_scale_timeouts()
