# Drawing configurations and episodes: PNG, SVG and animated GIF through cairo and giflib.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_render STATIC ${render_sources})
target_link_libraries(ffr_render PUBLIC ffr_env PRIVATE PkgConfig::CAIRO GIF::GIF)
ffr_project_target(ffr_render)
