add_library(ssao_raster
  src/image.cpp
  src/parallel.cpp
  src/rasterizer.cpp)
add_library(ssao::raster ALIAS ssao_raster)
set_target_properties(ssao_raster PROPERTIES EXPORT_NAME raster)
target_include_directories(ssao_raster PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_raster PUBLIC ssao::scenes PRIVATE TBB::tbb ssao_build_flags)
install(TARGETS ssao_raster EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
