# armlab_scenes: the OpenSceneGraph scene of a serial arm (no Qt). armlab_scenes_headless: an OSMesa off-screen
# renderer for it, kept in its own target so no Qt GUI / glvnd library ever precedes libOSMesa on a link line
# (stack-notes: "renders only if no glvnd library comes before libOSMesa.so.8").
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgViewer osgGA osgDB osgUtil)
pkg_check_modules(OSMESA REQUIRED osmesa)

add_library(armlab_scenes STATIC
  armlab/scenes/chain_pose.cpp
  armlab/scenes/arm_scene.cpp
  armlab/scenes/robot_pose.cpp
  armlab/scenes/urdf_visuals.cpp)
target_include_directories(armlab_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(armlab_scenes SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(armlab_scenes PUBLIC armlab_core ${OPENSCENEGRAPH_LIBRARIES})
target_compile_options(armlab_scenes PRIVATE -Wall -Wextra)
set_target_properties(armlab_scenes PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(armlab_scenes_headless STATIC armlab/scenes/headless_renderer.cpp)
target_include_directories(armlab_scenes_headless PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(armlab_scenes_headless SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
# The plain variable, first: an executable linking this target gets libOSMesa ahead of OSG's GL dependencies.
target_link_libraries(armlab_scenes_headless PUBLIC ${OSMESA_LINK_LIBRARIES} armlab_scenes)
target_compile_options(armlab_scenes_headless PRIVATE -Wall -Wextra)
