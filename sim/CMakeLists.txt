add_library(flatchute_sim STATIC
  core/config.cpp
  core/initial.cpp
  neighbor/verlet_list.cpp
  neighbor/spatial_sort.cpp
  contact/pair_forces.cpp
  schedule/doorbell.cpp
  schedule/slab_schedule.cpp
  walls/flat_walls.cpp
  walls/wall_force_profile.cpp
  average/sphere_weights.cpp
  average/moment_sums.cpp
  average/window_sums.cpp
  average/steady_state.cpp
  average/time_averages.cpp
  integrate/velocity_verlet.cpp
  integrate/simulation.cpp
  io/hdf5_file.cpp
  io/provenance.cpp
  io/grain_file.cpp
  io/initial_state.cpp
  io/snapshot.cpp
  io/series.cpp
  io/checkpoint.cpp
  io/averages_file.cpp
  io/xdmf.cpp
  io/trajectory_export.cpp
  io/lammps_data.cpp
  app/run.cpp
  ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_dependencies(flatchute_sim flatchute_version)
set_source_files_properties(${CMAKE_BINARY_DIR}/generated/version.cpp PROPERTIES GENERATED TRUE)
target_include_directories(flatchute_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_include_directories(flatchute_sim SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(flatchute_sim PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
                      ${HDF5_C_LIBRARIES})

add_executable(flatchute-sim app/main.cpp)
target_link_libraries(flatchute-sim PRIVATE flatchute_sim CLI11::CLI11)

add_executable(flatchute-export app/export_main.cpp)
target_link_libraries(flatchute-export PRIVATE flatchute_sim CLI11::CLI11)
