add_library(puppetry_motion
  bvh_read.cpp bvh_write.cpp contacts.cpp dual_quat.cpp edit.cpp file_io.cpp fk.cpp floor.cpp ik.cpp
  motion.cpp normalise.cpp positions_csv.cpp quat.cpp roles.cpp skeleton.cpp stats.cpp)
add_library(puppetry::motion ALIAS puppetry_motion)
set_target_properties(puppetry_motion PROPERTIES EXPORT_NAME motion OUTPUT_NAME puppetry_motion)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
target_include_directories(puppetry_motion PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_motion PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus Threads::Threads)
install(TARGETS puppetry_motion EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB motion_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${motion_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/motion)
