# Firmware-in-the-loop link: SIL (rec_core linked in) and PIL (simavr runs recovery.elf).
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
pkg_check_modules(LIBELF REQUIRED IMPORTED_TARGET libelf)

add_library(cs_fwlink STATIC fwlink.c fwlink_pins.c fwlink_sil.c fwlink_pil.c fwlink_avr_layout.c
            fwlink_elfcheck.c)
target_include_directories(cs_fwlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_fwlink PUBLIC rec_core PRIVATE PkgConfig::SIMAVR PkgConfig::LIBELF m)
if(REC_AVR_BUILT)
  target_compile_definitions(cs_fwlink PRIVATE CS_FW_DEFAULT_ELF="${REC_AVR_ELF}")
endif()

# PIL benchmark: 20 s of MCU time with a GPS NMEA stream and 50 Hz RC
add_executable(cs_pil_bench pil_bench.c)
target_link_libraries(cs_pil_bench PRIVATE cs_fwlink m)
if(TARGET recovery_avr)
  add_dependencies(cs_pil_bench recovery_avr)
endif()
target_sources(cs_pil_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/vehicle/nmea_writer.c)
target_include_directories(cs_pil_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/vehicle)

# the firmware as a board trigger (--firmware sil|pil): sensors -> pins -> firmware ->
# actuators, through the types of src/vehicle/board.h only
add_library(cs_fwtrigger STATIC fwlink_trigger.c)
target_include_directories(cs_fwtrigger PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_fwtrigger PUBLIC cs_fwlink cs_vehicle cs_model cs_physics m)
if(TARGET recovery_avr)
  add_dependencies(cs_fwtrigger recovery_avr)
endif()
