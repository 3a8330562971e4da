find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)
add_executable(motion_tests
  motion/quat_test.cpp motion/bvh_test.cpp motion/bvh_malformed_test.cpp motion/fk_test.cpp motion/edit_test.cpp
  motion/normalise_test.cpp motion/roles_test.cpp motion/contacts_test.cpp motion/ik_test.cpp motion/floor_test.cpp)
target_link_libraries(motion_tests PRIVATE puppetry::motion puppetry::models GTest::gtest_main)
target_compile_definitions(motion_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(motion_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(cli_tests app/cli_test.cpp app/cli_retarget_test.cpp app/cli_view_test.cpp app/cli_synth_test.cpp)
target_link_libraries(cli_tests PRIVATE puppetry::motion nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PUPPETRY_BIN="$<TARGET_FILE:puppetry>")
add_dependencies(cli_tests puppetry)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli")

add_executable(models_tests models/creature_test.cpp models/gait_test.cpp models/gait_options_test.cpp models/gait_physics_test.cpp
  models/pairs_test.cpp)
target_link_libraries(models_tests PRIVATE puppetry::models puppetry::metrics nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(models_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(models_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(sim_tests sim/model_test.cpp sim/dynamics_test.cpp sim/correction_test.cpp)
target_link_libraries(sim_tests PRIVATE puppetry::sim GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(metrics_tests metrics/phase_test.cpp)
target_link_libraries(metrics_tests PRIVATE puppetry::metrics puppetry::models nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(metrics_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(metrics_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(validate_tests validate/validate_test.cpp validate/layering_test.cpp)
target_link_libraries(validate_tests PRIVATE puppetry::validate nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(validate_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET puppetry-ae)
  target_compile_definitions(validate_tests PRIVATE PUPPETRY_AE_BIN="$<TARGET_FILE:puppetry-ae>")
  add_dependencies(validate_tests puppetry-ae)
endif()
gtest_discover_tests(validate_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(transfer_tests transfer/transfer_test.cpp)
target_link_libraries(transfer_tests PRIVATE puppetry::transfer GTest::gtest_main)
target_compile_definitions(transfer_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(transfer_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

if(TARGET puppetry_retarget)
  add_executable(retarget_tests retarget/topology_test.cpp retarget/features_test.cpp retarget/autoencoder_test.cpp
    retarget/latent_transfer_test.cpp)
  target_compile_options(retarget_tests PRIVATE -Wno-pedantic -Wno-unused-parameter)  # libtorch's headers
  target_link_libraries(retarget_tests PRIVATE puppetry::retarget puppetry::models GTest::gtest_main)
  target_compile_definitions(retarget_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(retarget_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

  add_executable(cli_ae_tests app/cli_autoencoder_test.cpp)
  target_link_libraries(cli_ae_tests PRIVATE puppetry::motion nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(cli_ae_tests PRIVATE PUPPETRY_BIN="$<TARGET_FILE:puppetry>")
  add_dependencies(cli_ae_tests puppetry puppetry-ae)
  gtest_discover_tests(cli_ae_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli")
endif()

add_executable(view_tests view/view_test.cpp)
target_link_libraries(view_tests PRIVATE puppetry::view GTest::gtest_main)
target_compile_definitions(view_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(view_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

add_executable(synth_tests synth/synth_test.cpp)
target_link_libraries(synth_tests PRIVATE puppetry::synth puppetry::models GTest::gtest_main)
target_compile_definitions(synth_tests PRIVATE PUPPETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(synth_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
