add_library(ssao_scenes
  src/mesh.cpp
  src/camera.cpp
  src/load_mesh.cpp
  src/scene_file.cpp
  src/builtin.cpp)
add_library(ssao::scenes ALIAS ssao_scenes)
set_target_properties(ssao_scenes PROPERTIES EXPORT_NAME scenes)
target_include_directories(ssao_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_scenes PUBLIC glm::glm PRIVATE OpenMeshCore ssao_build_flags)
install(TARGETS ssao_scenes EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
