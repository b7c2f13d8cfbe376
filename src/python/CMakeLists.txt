# The Python package `slamtune`: build/python/slamtune/ holds the package's Python files
# (copied from python/slamtune/) beside the compiled modules, so `PYTHONPATH=build/python`
# imports it from the build tree (the tests do) and `cmake --install build --component python`
# installs it (scripts/install-python.sh, docs/usage/python.md).
#
# Debian's interpreter, not whichever python3 comes first on PATH (pyenv's, a conda's): the
# modules are built for one interpreter's ABI, and Debian's numpy, pandas, pytest and matplotlib
# (apt) are the ones installed for /usr/bin/python3.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the slamtune package")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "SLAMTUNE_PYTHON needs python3-dev and pybind11-dev (bash "
                      "scripts/install-deps.sh installs them); or configure with "
                      "-DSLAMTUNE_PYTHON=OFF to build without the Python package")
endif()

set(SLAMTUNE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/slamtune)
set(SLAMTUNE_PYTHON_SOURCE_DIR ${CMAKE_SOURCE_DIR}/python/slamtune)
set(SLAMTUNE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
set(SLAMTUNE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE})

# A compiled module of the package: its .cpp files, linked against `libraries`.
function(slamtune_add_python_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  # NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects; it
  # only made the link slow).
  pybind11_add_module(${name} MODULE NO_EXTRAS ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${SLAMTUNE_SOURCE_ROOT})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  # Only the libraries a module calls are loaded when Python imports it.
  target_link_options(${name} PRIVATE -Wl,--as-needed)
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SLAMTUNE_PYTHON_PACKAGE_DIR})
  slamtune_set_warnings(${name})
  install(TARGETS ${name} LIBRARY DESTINATION ${SLAMTUNE_PYTHON_INSTALL_DIR}/slamtune
          COMPONENT python)
endfunction()

# Where `cmake --install build --component python --prefix VENV` puts the package: the
# interpreter's own site-packages layout below the prefix (lib/python3.11/site-packages).
if(NOT DEFINED SLAMTUNE_PYTHON_INSTALL_DIR)
  set(SLAMTUNE_PYTHON_INSTALL_DIR
      lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()

# slamtune._traj: trajectories and metrics. It links the lean copy of core and traj (the one
# of the lean `slamtune` program): no cairo, SQLite, OpenCV, so `import slamtune` stays quick.
slamtune_add_python_module(
  _traj
  SOURCES traj_module.cpp trajectory_arrays.cpp metric_calls.cpp metric_keywords.cpp
          python_errors.cpp json_to_python.cpp
  LIBRARIES slamtune_lean_layers)

# slamtune._study: studies (read as DataFrames, recommendation, importance) and ask/tell. It
# links the layers of a study, loaded by the package only when a study is first used. A shared
# object needs those static libraries position-independent.
# Every layer up to method: all but the SLAM system, the synthesiser, the report and the server
# (a layer added below method is then included without a change here).
set(study_libraries)
foreach(layer IN LISTS SLAMTUNE_LAYERS)
  if(TARGET slamtune_${layer} AND NOT layer MATCHES "^(vo|synth|report|serve)$")
    set_target_properties(slamtune_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    list(APPEND study_libraries slamtune_${layer})
  endif()
endforeach()
file(GLOB study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study_*.cpp)
slamtune_add_python_module(
  _study
  SOURCES ${study_sources} python_errors.cpp json_to_python.cpp trajectory_arrays.cpp
  LIBRARIES ${study_libraries})

# The package's Python files, copied into the build tree whenever one changes.
file(GLOB python_files CONFIGURE_DEPENDS RELATIVE ${SLAMTUNE_PYTHON_SOURCE_DIR}
     ${SLAMTUNE_PYTHON_SOURCE_DIR}/*.py)
set(copied_python_files)
foreach(file IN LISTS python_files)
  add_custom_command(
    OUTPUT ${SLAMTUNE_PYTHON_PACKAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${SLAMTUNE_PYTHON_SOURCE_DIR}/${file}
            ${SLAMTUNE_PYTHON_PACKAGE_DIR}/${file}
    DEPENDS ${SLAMTUNE_PYTHON_SOURCE_DIR}/${file}
    COMMENT "python/slamtune/${file}")
  list(APPEND copied_python_files ${SLAMTUNE_PYTHON_PACKAGE_DIR}/${file})
  install(FILES ${SLAMTUNE_PYTHON_SOURCE_DIR}/${file}
          DESTINATION ${SLAMTUNE_PYTHON_INSTALL_DIR}/slamtune COMPONENT python)
endforeach()
# Where the programs are (the ask/tell driver is slamtune-full), for the package in the build
# tree and installed from it; SLAMTUNE_BIN overrides it at run time.
file(WRITE ${SLAMTUNE_PYTHON_PACKAGE_DIR}/_paths.py
     "# Written by CMake (src/python/CMakeLists.txt).\nBIN_DIR = \"${CMAKE_BINARY_DIR}/bin\"\n")
install(FILES ${SLAMTUNE_PYTHON_PACKAGE_DIR}/_paths.py
        DESTINATION ${SLAMTUNE_PYTHON_INSTALL_DIR}/slamtune COMPONENT python)
# `slamtune_python` builds the whole package (modules and Python files).
add_custom_target(slamtune_python ALL DEPENDS ${copied_python_files})
add_dependencies(slamtune_python _traj _study)
