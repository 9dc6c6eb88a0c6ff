add_library(flatchute_analysis STATIC
  io/table.cpp
  io/run_data.cpp
  io/window_file.cpp
  profiles/window.cpp
  profiles/flow_profiles.cpp
  profiles/regime.cpp
  app/analyze.cpp
  fit/least_squares.cpp
  fit/bagnold.cpp
  fit/mu_i.cpp
  fit/sweep.cpp
  structure/bond_order.cpp)
target_include_directories(flatchute_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(ZLIB REQUIRED)
target_link_libraries(flatchute_analysis PUBLIC flatchute_sim PkgConfig::GSL NLopt::nlopt ZLIB::ZLIB)

add_executable(flatchute-analyze app/analyze_main.cpp)
target_link_libraries(flatchute-analyze PRIVATE flatchute_analysis CLI11::CLI11)

add_executable(flatchute-fit fit/fit_main.cpp)
target_link_libraries(flatchute-fit PRIVATE flatchute_analysis CLI11::CLI11)

add_executable(flatchute-bond-order app/bond_order_main.cpp)
target_link_libraries(flatchute-bond-order PRIVATE flatchute_analysis CLI11::CLI11)
