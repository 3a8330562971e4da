# The view: scenes of a clip, its simulated twin and its source (no OpenGL), drawn offscreen
# through EGL or in a GLFW window with Dear ImGui panels. Apart from sim/ and validate/ so that
# they, and batch validation, link no OpenGL.
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(glfw3 3.3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_library(IMGUI_LIBRARY NAMES imgui REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)  # Debian's imgui takes stb_truetype and stb_rect_pack from it
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
add_library(puppetry_view findings.cpp gl_context.cpp image.cpp render.cpp scene.cpp stage.cpp)
add_library(puppetry::view ALIAS puppetry_view)
set_target_properties(puppetry_view PROPERTIES EXPORT_NAME view OUTPUT_NAME puppetry_view)
target_include_directories(puppetry_view PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/puppetry>)
target_link_libraries(puppetry_view PUBLIC puppetry::validate puppetry::sim mujoco::mujoco PRIVATE OpenGL::EGL nlohmann_json::nlohmann_json)
# stb's implementation trips -Wextra's unused-parameter and missing-field warnings.
set_source_files_properties(image.cpp PROPERTIES COMPILE_OPTIONS "-Wno-missing-field-initializers;-Wno-unused-parameter;-Wno-sign-compare")

# The window: its own library so that offscreen rendering needs no GLFW or X.
add_library(puppetry_viewer viewer.cpp)
add_library(puppetry::viewer ALIAS puppetry_viewer)
set_target_properties(puppetry_viewer PROPERTIES EXPORT_NAME viewer OUTPUT_NAME puppetry_viewer)
target_include_directories(puppetry_viewer PRIVATE ${IMGUI_INCLUDE_DIR})
target_link_libraries(puppetry_viewer PUBLIC puppetry_view PRIVATE glfw OpenGL::GL ${IMGUI_LIBRARY} ${STB_LIBRARY} nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

install(TARGETS puppetry_view puppetry_viewer EXPORT puppetryTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB view_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${view_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry/view)
