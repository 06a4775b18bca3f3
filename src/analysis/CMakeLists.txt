# Experiments over environments and controllers: rollouts, summaries, run folders.
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_analysis STATIC ${analysis_sources})
target_link_libraries(ffr_analysis PUBLIC ffr_env ffr_render ffr_learn)
ffr_project_target(ffr_analysis)
