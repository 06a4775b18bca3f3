# Drawing configurations and episodes: PNG, SVG and animated GIF through cairo and giflib,
# and the self-contained HTML episode viewer.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(viewer_sources ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css
                   ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
set(viewer_page ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
add_custom_command(
  OUTPUT ${viewer_page}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/viewer -DOUTPUT=${viewer_page}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedViewer.cmake
  DEPENDS ${viewer_sources} ${PROJECT_SOURCE_DIR}/cmake/EmbedViewer.cmake
  COMMENT "Embedding the episode viewer's page")
add_library(ffr_render STATIC ${render_sources} ${viewer_page})
# The generated page is one long string literal: nothing to gain from batching it.
set_source_files_properties(${viewer_page} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(ffr_render PUBLIC ffr_env PRIVATE PkgConfig::CAIRO GIF::GIF)
ffr_project_target(ffr_render)
