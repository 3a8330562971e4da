find_package(tomlplusplus REQUIRED)
add_library(puppetry_transfer analysis.cpp body.cpp chains.cpp correspondence.cpp foot_lock.cpp gait_transfer.cpp kinematic.cpp retarget.cpp source.cpp yardstick.cpp)
add_library(puppetry::transfer ALIAS puppetry_transfer)
set_target_properties(puppetry_transfer PROPERTIES EXPORT_NAME transfer OUTPUT_NAME puppetry_transfer)
target_include_directories(puppetry_transfer PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_transfer PUBLIC puppetry::motion puppetry::models puppetry::metrics PRIVATE tomlplusplus::tomlplusplus)
install(TARGETS puppetry_transfer EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB transfer_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${transfer_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/transfer)
