find_package(benchmark REQUIRED)
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE puppetry::motion puppetry::models benchmark::benchmark)
target_compile_definitions(bench_motion PRIVATE PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_gait bench_gait.cpp)
target_link_libraries(bench_gait PRIVATE puppetry::models benchmark::benchmark)

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE puppetry::sim benchmark::benchmark)

add_executable(bench_transfer bench_transfer.cpp)
target_link_libraries(bench_transfer PRIVATE puppetry::transfer benchmark::benchmark)
target_compile_definitions(bench_transfer PRIVATE PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET puppetry_retarget)
  add_executable(bench_retarget bench_retarget.cpp)
  target_link_libraries(bench_retarget PRIVATE puppetry::retarget benchmark::benchmark)
  target_compile_options(bench_retarget PRIVATE -Wno-pedantic -Wno-unused-parameter)  # libtorch's headers
  target_compile_definitions(bench_retarget PRIVATE PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_neural bench_neural.cpp)
  target_link_libraries(bench_neural PRIVATE puppetry::retarget benchmark::benchmark)
  target_compile_options(bench_neural PRIVATE -Wno-pedantic -Wno-unused-parameter)
  target_compile_definitions(bench_neural PRIVATE PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

find_package(Threads REQUIRED)
add_executable(bench_witness bench_witness.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(bench_witness PRIVATE puppetry::validate nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bench_witness PRIVATE PUPPETRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE puppetry::view benchmark::benchmark)
add_executable(bench_predictive bench_predictive.cpp)
target_link_libraries(bench_predictive PRIVATE puppetry::validate)
