file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ffr ${app_sources})
target_link_libraries(ffr PRIVATE ffr_analysis CLI11::CLI11)
ffr_project_target(ffr)
