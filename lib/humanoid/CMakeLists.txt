# The multibody humanoid in MuJoCo (docs/humanoid.md): the model file
# (hrp4_class.xml), its indices and LIP parameters, and the plant.
# Debian's mujocoConfig.cmake (2.2.2-3) names an include directory the
# package does not ship (/usr/include/libqhull_r), so the library is found
# directly instead of through the imported target.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
steplab_add_library(NAME humanoid ROOT lib
  SOURCES humanoid_model.cc mujoco_plant.cc
  DEPS steplab::walk steplab::scenario ${MUJOCO_LIBRARY} Eigen3::Eigen)
target_include_directories(steplab_humanoid SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(steplab_humanoid PRIVATE
  STEPLAB_HUMANOID_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  STEPLAB_HUMANOID_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/steplab/models")
install(FILES hrp4_class.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/steplab/models)
