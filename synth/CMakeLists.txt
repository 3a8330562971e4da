# Example-based synthesis (GenMM-style patch matching) and the examples retargeting method: Eigen
# only, no training, no libtorch.
add_library(puppetry_synth examples.cpp feet.cpp genmm.cpp patches.cpp quality.cpp)
add_library(puppetry::synth ALIAS puppetry_synth)
set_target_properties(puppetry_synth PROPERTIES EXPORT_NAME synth OUTPUT_NAME puppetry_synth)
target_include_directories(puppetry_synth PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
find_package(Threads REQUIRED)
target_link_libraries(puppetry_synth PUBLIC puppetry::motion puppetry::transfer PRIVATE Threads::Threads)
install(TARGETS puppetry_synth EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB synth_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${synth_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/synth)
