# The built-in body plans are TOML files compiled into the library.
set(builtin_plans human dog hexapod)
set(plan_entries "")
foreach(plan IN LISTS builtin_plans)
  set(plan_file ${CMAKE_CURRENT_SOURCE_DIR}/creatures/${plan}.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${plan_file})
  file(READ ${plan_file} plan_text)
  string(APPEND plan_entries "    {\"${plan}\", R\"puppetry_toml(${plan_text})puppetry_toml\"},\n")
endforeach()
configure_file(builtin_plans.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp @ONLY)

add_library(puppetry_models
  builtin_skeletons.cpp creature.cpp gait.cpp gait_path.cpp gait_table.cpp leg_ik.cpp mass.cpp mjcf.cpp pairs.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cpp)
add_library(puppetry::models ALIAS puppetry_models)
set_target_properties(puppetry_models PROPERTIES EXPORT_NAME models OUTPUT_NAME puppetry_models)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
target_include_directories(puppetry_models PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_models PUBLIC puppetry::motion
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
install(TARGETS puppetry_models EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB models_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${models_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/models)
