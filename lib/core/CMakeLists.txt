hvio_add_module(core
  SOURCES camera.cpp error.cpp lie.cpp time.cpp
  DEPENDS Eigen3::Eigen opencv_core)
# core/version.h: the version of project(VERSION), the one place it is written, and the git
# revision of the build (git_revision.cmake, run at every build).
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/core/version.h @ONLY)
target_include_directories(hvio_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
set(git_revision_cpp ${PROJECT_BINARY_DIR}/generated/core/git_revision.cpp)
add_custom_target(hvio_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_revision_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${git_revision_cpp}
  COMMENT "git revision")
target_sources(hvio_core PRIVATE ${git_revision_cpp})
add_dependencies(hvio_core hvio_git_revision)
