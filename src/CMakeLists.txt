pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

# model: parameter table, loader, overrides
add_library(cs_model STATIC model/model.c)
target_include_directories(cs_model PUBLIC model)
target_link_libraries(cs_model PUBLIC m)

# physics: atmosphere, wind, inflation, design, 2-DOF (no ODE here)
file(GLOB CS_PHYSICS_SRC CONFIGURE_DEPENDS physics/*.c)
add_library(cs_physics STATIC ${CS_PHYSICS_SRC})
target_include_directories(cs_physics PUBLIC physics)
target_link_libraries(cs_physics PUBLIC cs_model PkgConfig::GSL m)

# output: directories, CSV, JSON, plots
file(GLOB CS_OUTPUT_SRC CONFIGURE_DEPENDS output/*.c)
add_library(cs_output STATIC ${CS_OUTPUT_SRC})
target_include_directories(cs_output PUBLIC output)
target_link_libraries(cs_output PUBLIC PkgConfig::CJSON PkgConfig::PLPLOT m)

# vehicle (UAV flight, failures, sensors)
file(GLOB CS_VEHICLE_SRC CONFIGURE_DEPENDS vehicle/*.c)
if(CS_VEHICLE_SRC)
  add_library(cs_vehicle STATIC ${CS_VEHICLE_SRC})
  target_include_directories(cs_vehicle PUBLIC vehicle)
  target_link_libraries(cs_vehicle PUBLIC cs_physics)
endif()

# dynamics: the only code that includes <ode/ode.h>
file(GLOB CS_DYN_SRC CONFIGURE_DEPENDS dynamics/*.c)
add_library(cs_dynamics STATIC ${CS_DYN_SRC})
target_include_directories(cs_dynamics PUBLIC dynamics app)
target_link_libraries(cs_dynamics PUBLIC cs_physics cs_output PkgConfig::ODE)
if(TARGET cs_vehicle)
  target_link_libraries(cs_dynamics PUBLIC cs_vehicle)
endif()

# firmware-in-the-loop (SIL links rec_core, PIL runs the AVR ELF in simavr): own CMakeLists
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fwlink/CMakeLists.txt)
  add_subdirectory(fwlink)
  if(TARGET cs_fwlink)
    target_link_libraries(cs_dynamics PUBLIC cs_fwlink)
    target_compile_definitions(cs_dynamics PUBLIC CS_HAVE_FWLINK=1)
  endif()
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

file(GLOB CS_APP_SRC CONFIGURE_DEPENDS app/*.c)
add_executable(chutesim ${CS_APP_SRC})
set_target_properties(chutesim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(chutesim PRIVATE CS_VERSION="${PROJECT_VERSION}")
target_link_libraries(chutesim PRIVATE cs_dynamics cs_physics cs_output cs_model)
if(TARGET cs_render)
  target_link_libraries(chutesim PRIVATE cs_render)
  target_compile_definitions(chutesim PRIVATE CS_HAVE_RENDER=1)
endif()
