cmake_minimum_required(VERSION 3.20)
project(puppetry VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PUPPETRY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PUPPETRY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(PUPPETRY_SANITIZE "Build everything with AddressSanitizer + UBSan" OFF)
option(PUPPETRY_BUILD_RETARGET "Build retarget/ and the autoencoder commands (libtorch)" ON)

if(PUPPETRY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(PUPPETRY_BUILD_RETARGET)
  find_package(Torch REQUIRED)  # here, so its imported targets are seen by every folder
  set(PUPPETRY_TORCH_DEPENDENCY "find_dependency(Torch)")
endif()

add_subdirectory(motion)
add_subdirectory(models)
add_subdirectory(sim)
add_subdirectory(metrics)
add_subdirectory(transfer)
add_subdirectory(validate)
add_subdirectory(view)
add_subdirectory(synth)
if(PUPPETRY_BUILD_RETARGET)
  add_subdirectory(retarget)
endif()
add_subdirectory(app)

if(PUPPETRY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PUPPETRY_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# find_package(puppetry) support: targets, version and config files.
include(CMakePackageConfigHelpers)
install(EXPORT puppetryTargets NAMESPACE puppetry:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
configure_package_config_file(cmake/puppetryConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/puppetryConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
