# Experiments over environments and controllers (policies, scripted ones, the planner):
# rollouts, summaries, run folders, and demonstration datasets in HDF5 (the C API,
# private: no public header includes hdf5.h).
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_analysis STATIC ${analysis_sources})
target_link_libraries(ffr_analysis PUBLIC ffr_env ffr_render ffr_learn ffr_plan PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(ffr_analysis SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
ffr_project_target(ffr_analysis)
