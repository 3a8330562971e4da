find_package(mujoco REQUIRED)
find_package(Ceres REQUIRED)
add_library(puppetry_sim contact_fit.cpp dynamics.cpp model.cpp predictive.cpp replay.cpp search.cpp support.cpp support_shift.cpp tracking.cpp)
add_library(puppetry::sim ALIAS puppetry_sim)
set_target_properties(puppetry_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME puppetry_sim)
target_include_directories(puppetry_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
find_package(Threads REQUIRED)
target_link_libraries(puppetry_sim PUBLIC puppetry::models mujoco::mujoco PRIVATE Ceres::ceres Threads::Threads)
install(TARGETS puppetry_sim EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB sim_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${sim_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/sim)
