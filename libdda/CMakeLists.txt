# The engine: Eigen only. No CGAL, no GSL, no Python here.
file(GLOB DDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dda STATIC ${DDA_SOURCES})
add_library(dda::dda ALIAS dda)
target_include_directories(dda PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(dda PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
