add_library(ssao_scenes
  src/mesh.cpp
  src/camera.cpp
  src/text_io.cpp
  src/parsed_mesh.cpp
  src/parse_obj.cpp
  src/ply_header.cpp
  src/parse_ply.cpp
  src/parse_off.cpp
  src/parse_stl.cpp
  src/openmesh_log.cpp
  src/openmesh_import.cpp
  src/load_mesh.cpp
  src/transform.cpp
  src/scene_file.cpp
  src/builtin.cpp
  src/default_scene.cpp)
add_library(ssao::scenes ALIAS ssao_scenes)
set_target_properties(ssao_scenes PROPERTIES EXPORT_NAME scenes)
target_include_directories(ssao_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_scenes PUBLIC ssao::core glm::glm PRIVATE OpenMeshCore ssao_build_flags)
install(TARGETS ssao_scenes EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES data/default.scene DESTINATION ${CMAKE_INSTALL_DATADIR}/ssao)
