add_library(crashreel_kinematics
  error.cpp
  units.cpp
  bryant.cpp
  euler.cpp
  pose.cpp
  pose_track.cpp
  rigid_fit.cpp
  mesh.cpp
  run.cpp
  joint_tree.cpp
  module_loader.cpp
)
target_include_directories(crashreel_kinematics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crashreel_kinematics PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS} PRIVATE crashreel_warnings)
