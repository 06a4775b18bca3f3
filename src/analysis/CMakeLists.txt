# Experiments over environments and controllers (policies, scripted ones, the planner):
# rollouts, summaries, run folders, and demonstration datasets in HDF5 (the C API,
# private: no public header includes hdf5.h), and MPI when found (private to process_group.cpp).
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_analysis STATIC ${analysis_sources})
target_link_libraries(ffr_analysis PUBLIC ffr_env ffr_render ffr_learn ffr_plan PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(ffr_analysis SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
if(MPI_C_FOUND)
  target_link_libraries(ffr_analysis PRIVATE MPI::MPI_C)
  # Only process_group.cpp sees MPI, and only its C API (the deprecated C++ bindings would
  # need libmpi_cxx).
  set_source_files_properties(process_group.cpp PROPERTIES
    COMPILE_DEFINITIONS "FFR_HAVE_MPI;OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
endif()
ffr_project_target(ffr_analysis)
