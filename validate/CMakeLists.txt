find_package(nlohmann_json 3 REQUIRED)
add_library(puppetry_validate body_metrics.cpp corruption.cpp grading.cpp metric_table.cpp plausibility.cpp report.cpp subject.cpp)
add_library(puppetry::validate ALIAS puppetry_validate)
set_target_properties(puppetry_validate PROPERTIES EXPORT_NAME validate OUTPUT_NAME puppetry_validate)
target_include_directories(puppetry_validate PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_validate PUBLIC puppetry::motion puppetry::models puppetry::sim puppetry::metrics puppetry::transfer
  PRIVATE nlohmann_json::nlohmann_json)
install(TARGETS puppetry_validate EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB validate_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${validate_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/validate)
