find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# What both binaries share: input, the CLI runner and the retargeting commands. Not the simulator:
# puppetry-ae validates through `puppetry validate` (validation_child.cpp).
add_library(puppetry_app_common OBJECT cmd_convert.cpp cmd_creature.cpp cmd_gait.cpp cmd_info.cpp cmd_strip.cpp
  cmd_retarget.cpp cmd_eval_retarget.cpp eval_report.cpp forward_ae.cpp input.cpp run_cli.cpp validation_child.cpp)
target_link_libraries(puppetry_app_common PUBLIC puppetry::motion puppetry::models puppetry::metrics puppetry::transfer
  CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(puppetry main.cpp cmd_model.cpp cmd_validate.cpp cmd_view.cpp cmd_synthesize.cpp)
# libtorch's headers set off -Wpedantic and -Wextra warnings of their own.
set_source_files_properties(cmd_autoencoder.cpp cmd_transfer.cpp PROPERTIES COMPILE_OPTIONS "-Wno-pedantic;-Wno-unused-parameter")
target_link_libraries(puppetry PRIVATE puppetry_app_common puppetry::validate puppetry::sim puppetry::view puppetry::viewer puppetry::synth)
# The autoencoder commands: their own binary, since libtorch takes about a second to load.
if(TARGET puppetry_retarget)
  add_executable(puppetry-ae main_ae.cpp cmd_autoencoder.cpp cmd_transfer.cpp)
  target_link_libraries(puppetry-ae PRIVATE puppetry_app_common puppetry::retarget puppetry::synth)
  add_dependencies(puppetry puppetry-ae)
  install(TARGETS puppetry-ae RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS puppetry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
