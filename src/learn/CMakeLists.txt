# Learning (libtorch): the PPO core and one small file per algorithm.
file(GLOB learn_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_learn STATIC ${learn_sources})
target_link_libraries(ffr_learn PUBLIC ffr_env ${TORCH_LIBRARIES} PRIVATE ${CMAKE_DL_LIBS})
ffr_project_target(ffr_learn)
