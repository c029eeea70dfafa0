cmake_minimum_required(VERSION 3.20)
project(chutesim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CHUTESIM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CHUTESIM_COVERAGE "Build firmware core with gcov coverage" OFF)
option(CHUTESIM_AVR "Build the ATmega328P firmware with avr-gcc" ON)

add_compile_options(-Wall -Wextra -Werror -Wmissing-prototypes -Wno-format-truncation)
if(CHUTESIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_definitions(_DEFAULT_SOURCE)
enable_testing()
find_package(PkgConfig REQUIRED)

add_subdirectory(firmware)
add_subdirectory(src)
add_subdirectory(tests)
