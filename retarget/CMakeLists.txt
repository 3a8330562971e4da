add_library(puppetry_retarget topology.cpp)
add_library(puppetry::retarget ALIAS puppetry_retarget)
set_target_properties(puppetry_retarget PROPERTIES EXPORT_NAME retarget OUTPUT_NAME puppetry_retarget)
target_include_directories(puppetry_retarget PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_retarget PUBLIC puppetry::motion)
install(TARGETS puppetry_retarget EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB retarget_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${retarget_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/retarget)
