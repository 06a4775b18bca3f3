# The simulator, tasks, rewards, conflicts, metrics and termination: Box2D and Eigen only.
file(GLOB env_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_env STATIC ${env_sources})
target_link_libraries(ffr_env PUBLIC ffr_core ffr_deploy PRIVATE box2d::box2d)
ffr_project_target(ffr_env)
