# What every layer shares and no simulator concept needs: errors, atomic file writes,
# progress lines, run information, the thread pool, the settings' JSON mapping, and the
# basic types (Vec2, ModuleMask). Eigen and nlohmann-json only.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_core STATIC ${core_sources})
target_include_directories(ffr_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(ffr_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(ffr_core ffr_build_info)
ffr_project_target(ffr_core)
