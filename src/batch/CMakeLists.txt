# cs_batch: dispersions, per-sample seeding, the worker pool, statistics and the outputs of
# `chutesim montecarlo` and `chutesim sweep` (docs/MONTECARLO.md).
add_library(cs_batch STATIC disperse.c batch_mission.c pool.c stats.c mc_args.c montecarlo.c
                            sweep.c mc_plots.c)
target_include_directories(cs_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_batch PUBLIC cs_mission cs_output cs_model PkgConfig::GSL
                      PkgConfig::CJSON PkgConfig::PLPLOT m)
target_link_libraries(chutesim PRIVATE cs_batch)
