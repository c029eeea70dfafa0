# Off-screen renderer: OSMesa + libpng + FreeType; OSMesa/GL stay inside this directory.
pkg_check_modules(CS_RENDER_PKG REQUIRED IMPORTED_TARGET GLOBAL osmesa libpng freetype2 libcjson)
find_package(Threads REQUIRED)

add_library(cs_render STATIC render.c run_data.c scene.c hud.c png_out.c synth.c
            run_events.c settle.c airframe.c)
target_include_directories(cs_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cs_render PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(cs_render PUBLIC cs_output PkgConfig::CS_RENDER_PKG Threads::Threads m)

add_executable(cs_render_bench bench.c)
target_compile_definitions(cs_render_bench PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(cs_render_bench PRIVATE cs_render)
