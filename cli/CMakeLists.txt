# The installed `dda` executable (target dda_cli, file name dda): run, scene.
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
add_executable(dda_cli main.cpp run_command.cpp scene_command.cpp generic_output.cpp)
set_target_properties(dda_cli PROPERTIES OUTPUT_NAME dda)
target_link_libraries(dda_cli PRIVATE dda::dda Boost::program_options nlohmann_json::nlohmann_json)
install(TARGETS dda_cli RUNTIME DESTINATION bin)
