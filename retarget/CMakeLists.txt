find_package(nlohmann_json 3 REQUIRED)
add_library(puppetry_retarget tensor_file.cpp topology.cpp layers.cpp autoencoder.cpp features.cpp model.cpp evaluate.cpp adamw.cpp training.cpp cpu.cpp
  latent_map.cpp transfer_data.cpp latent_transfer.cpp neural_retarget.cpp stream.cpp)
add_library(puppetry::retarget ALIAS puppetry_retarget)
set_target_properties(puppetry_retarget PROPERTIES EXPORT_NAME retarget OUTPUT_NAME puppetry_retarget)
target_include_directories(puppetry_retarget PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
# libtorch's headers set off -Wpedantic and -Wextra warnings of their own.
target_compile_options(puppetry_retarget PRIVATE -Wno-pedantic -Wno-unused-parameter)
target_link_libraries(puppetry_retarget PUBLIC puppetry::motion puppetry::models puppetry::metrics puppetry::transfer torch PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
install(TARGETS puppetry_retarget EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB retarget_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${retarget_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/retarget)
