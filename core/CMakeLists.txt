# armlab_core: models, dynamics, kinematics, controllers, IK, trajectories, perturbations,
# metrics, simulator and scenario I/O. No Qt dependency (style.md §1).
file(GLOB_RECURSE ARMLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/armlab/*.cpp)
add_library(armlab_core STATIC ${ARMLAB_CORE_SOURCES})
target_include_directories(armlab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armlab_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json muparser::muparser)
# URDF import (model/urdf_import.*, issue 13): urdfdom (BSD) parses the files.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
target_link_libraries(armlab_core PRIVATE PkgConfig::URDFDOM)
target_compile_options(armlab_core PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(armlab_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The LMI module links the DSDP semidefinite-programming library (issue 5).
find_library(DSDP_LIBRARY dsdp)
find_package(LAPACK)
if(DSDP_LIBRARY)
  target_link_libraries(armlab_core PUBLIC ${DSDP_LIBRARY} ${LAPACK_LIBRARIES})
  target_compile_definitions(armlab_core PUBLIC ARMLAB_HAVE_DSDP=1)
endif()

# Named presets are scenario files in resources/presets/*.json, embedded into the library so the CLI and the GUI
# can list and run them without locating files at run time.
file(GLOB ARMLAB_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/presets/*.json)
set(ARMLAB_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
add_custom_command(
  OUTPUT ${ARMLAB_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARMLAB_PRESETS_CPP} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/resources/presets
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  DEPENDS ${ARMLAB_PRESET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  COMMENT "Embedding scenario presets")
target_sources(armlab_core PRIVATE ${ARMLAB_PRESETS_CPP})

# The shipped robots, resources/robots/*.urdf, embedded the same way (model/robot_library.hpp).
file(GLOB ARMLAB_ROBOT_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/robots/*.urdf)
set(ARMLAB_ROBOTS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_robots.cpp)
add_custom_command(
  OUTPUT ${ARMLAB_ROBOTS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARMLAB_ROBOTS_CPP} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/resources/robots
          -DEXTENSION=urdf -DHEADER=armlab/model/robot_library.hpp -DTYPE=EmbeddedRobotFile
          -DFUNCTION=embeddedRobotFiles -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  DEPENDS ${ARMLAB_ROBOT_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  COMMENT "Embedding robot URDFs")
target_sources(armlab_core PRIVATE ${ARMLAB_ROBOTS_CPP})

# The integrator's inner loop (simulator, controllers, the 2-link model, trajectories) runs loops over 2–6 entries.
# GCC's loop vectoriser wraps each in run-time alias checks and peeling that cost more than they save at that size
# (bench/core with callgrind: see docs/models.md, "Speed"); Eigen's own explicit vectorisation is unaffected.
set_source_files_properties(
  ${CMAKE_CURRENT_SOURCE_DIR}/armlab/sim/simulator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/armlab/control/classical_controllers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/armlab/control/neural_controllers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/armlab/model/two_link_arm.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/armlab/trajectory/trajectory.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")

# Sweeps (issue 12): oneTBB runs the draws on every core; the MAT export of the rows uses libmatio.
find_package(TBB REQUIRED)
target_link_libraries(armlab_core PUBLIC TBB::tbb)
# libmatio is loaded when the first MAT-file is written (util/matio_library.*), not linked: it brings HDF5 and ~30
# libraries (curl, OpenSSL, GnuTLS, Kerberos, LDAP) that every armlab-cli command paid for at start-up (issue 16).
# Only its header is used at build time; the run-time name is the library's SONAME.
pkg_check_modules(MATIO REQUIRED matio)
target_include_directories(armlab_core PUBLIC ${MATIO_INCLUDE_DIRS})
find_library(ARMLAB_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND objdump -p ${ARMLAB_MATIO_LIBRARY} OUTPUT_VARIABLE ARMLAB_MATIO_HEADERS ERROR_QUIET)
if(ARMLAB_MATIO_HEADERS MATCHES "SONAME +([^ \n]+)")
  set(ARMLAB_MATIO_SONAME ${CMAKE_MATCH_1})
else()
  get_filename_component(ARMLAB_MATIO_SONAME ${ARMLAB_MATIO_LIBRARY} NAME)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/armlab/util/matio_library.cpp PROPERTIES
                            COMPILE_DEFINITIONS "ARMLAB_MATIO_SONAME=\"${ARMLAB_MATIO_SONAME}\"")
target_link_libraries(armlab_core PUBLIC ${CMAKE_DL_LIBS})
# Sweep presets: resources/sweeps/*.json embedded like the scenario presets.
file(GLOB ARMLAB_SWEEP_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/sweeps/*.json)
set(ARMLAB_SWEEP_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_sweep_presets.cpp)
add_custom_command(
  OUTPUT ${ARMLAB_SWEEP_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARMLAB_SWEEP_PRESETS_CPP} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/resources/sweeps
          -DEXTENSION=json -DHEADER=armlab/sweep/sweep_presets.hpp -DTYPE=EmbeddedPreset -DFUNCTION=embeddedSweepPresets
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  DEPENDS ${ARMLAB_SWEEP_PRESET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  COMMENT "Embedding sweep presets")
target_sources(armlab_core PRIVATE ${ARMLAB_SWEEP_PRESETS_CPP})
