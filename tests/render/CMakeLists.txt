# Renderer tests (cmocka): one CTest test per cmocka test, selected by name filter.
pkg_check_modules(CS_RENDER_TEST_PKG REQUIRED IMPORTED_TARGET cmocka libpng)

add_executable(test_render test_render.c)
target_link_libraries(test_render PRIVATE cs_render PkgConfig::CS_RENDER_TEST_PKG)

foreach(t frame_structure ground_camera frame_count missing_dir missing_trajectory
          malformed_trajectory malformed_optional_files force_and_tmp compare
          video_without_ffmpeg video_with_ffmpeg bad_options)
  add_test(NAME render_${t} COMMAND test_render test_${t})
  set_tests_properties(render_${t} PROPERTIES TIMEOUT 120 ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
