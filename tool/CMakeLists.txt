# The command-line tool `ssao`: subcommands on top of the three libraries. Image files are written
# here, at the edge, through OpenImageIO.
add_library(ssao_io STATIC image_io.cpp cli_args.cpp)
target_include_directories(ssao_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssao_io PUBLIC ssao::ssao PkgConfig::OIIO PRIVATE ssao_build_flags)

add_executable(ssao_cli main.cpp render_command.cpp)
set_target_properties(ssao_cli PROPERTIES OUTPUT_NAME ssao)
target_link_libraries(ssao_cli PRIVATE ssao_io ssao::ssao ssao_build_flags)
install(TARGETS ssao_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
