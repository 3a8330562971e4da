find_package(Ceres REQUIRED)
add_library(puppetry_metrics gait_timing.cpp phase.cpp strip.cpp svg.cpp)
add_library(puppetry::metrics ALIAS puppetry_metrics)
set_target_properties(puppetry_metrics PROPERTIES EXPORT_NAME metrics OUTPUT_NAME puppetry_metrics)
target_include_directories(puppetry_metrics PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_metrics PUBLIC puppetry::motion PRIVATE Ceres::ceres)
install(TARGETS puppetry_metrics EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB metrics_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${metrics_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/metrics)
