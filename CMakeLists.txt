cmake_minimum_required(VERSION 3.16)
project(flapfe VERSION 0.9.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(BUILD_SHARED_LIBS "Build libflapfe as a shared library" ON)
option(FLAPFE_BUILD_TESTS "Build the CMocka tests" ON)
option(FLAPFE_BUILD_EXAMPLES "Build the examples" ON)
option(FLAPFE_BUILD_BENCH "Build the benchmarks" ON)
option(FLAPFE_WERROR "Treat warnings as errors" OFF)
option(FLAPFE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FLAPFE_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
set(FLAPFE_ARPACK "AUTO" CACHE STRING "Use ARPACK-ng: AUTO, ON or OFF")
set_property(CACHE FLAPFE_ARPACK PROPERTY STRINGS AUTO ON OFF)
set(FLAPFE_CHOLMOD "AUTO" CACHE STRING "Use SuiteSparse CHOLMOD for the sparse factor: AUTO, ON or OFF")
set_property(CACHE FLAPFE_CHOLMOD PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(FLAPFE_LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FLAPFE_BLAS IMPORTED_TARGET openblas)
set(FLAPFE_BLAS_PC openblas)
if(NOT FLAPFE_BLAS_FOUND)
  pkg_check_modules(FLAPFE_BLAS REQUIRED IMPORTED_TARGET blas)
  set(FLAPFE_BLAS_PC blas)
endif()
set(FLAPFE_HAVE_ARPACK OFF)
if(NOT FLAPFE_ARPACK STREQUAL "OFF")
  if(FLAPFE_ARPACK STREQUAL "ON")
    pkg_check_modules(FLAPFE_ARPACKPC REQUIRED IMPORTED_TARGET arpack)
  else()
    pkg_check_modules(FLAPFE_ARPACKPC IMPORTED_TARGET arpack)
  endif()
  if(FLAPFE_ARPACKPC_FOUND)
    set(FLAPFE_HAVE_ARPACK ON)
  endif()
endif()
set(FLAPFE_HAVE_CHOLMOD OFF)
if(NOT FLAPFE_CHOLMOD STREQUAL "OFF")
  find_path(FLAPFE_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
  find_library(FLAPFE_CHOLMOD_LIB cholmod)
  if(FLAPFE_CHOLMOD_INCLUDE AND FLAPFE_CHOLMOD_LIB)
    set(FLAPFE_HAVE_CHOLMOD ON)
  elseif(FLAPFE_CHOLMOD STREQUAL "ON")
    message(FATAL_ERROR "FLAPFE_CHOLMOD=ON but cholmod.h / libcholmod were not found "
                        "(Debian: libsuitesparse-dev)")
  endif()
endif()
message(STATUS "flapfe: ARPACK path ${FLAPFE_HAVE_ARPACK}, CHOLMOD ${FLAPFE_HAVE_CHOLMOD}, "
               "BLAS via ${FLAPFE_BLAS_PC}")

set(FLAPFE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
if(FLAPFE_WERROR)
  list(APPEND FLAPFE_WARNINGS -Werror)
endif()
if(FLAPFE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FLAPFE_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

configure_file(include/flapfe/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/flapfe/version.h @ONLY)

add_library(flapfe
  src/core/error.c src/core/alloc.c src/core/version.c src/core/vecops.c src/core/abi.c
  src/element/gauss.c src/element/section.c src/element/bfs_shape.c
  src/element/bfs_matrices.c src/element/bfs_inertia.c src/element/bfs_geometric.c
  src/element/bfs_vonkarman_tab.c src/element/bfs_vonkarman.c src/element/bfs_vonkarman_viscous.c
  src/kinematics/kinematics.c src/kinematics/laws.c src/kinematics/ramp.c
  src/kinematics/spline.c src/kinematics/mounting.c src/kinematics/mount_geometry.c
  src/assembly/material.c src/assembly/mesh.c src/assembly/mesh_explicit.c
  src/assembly/numbering.c src/assembly/band.c src/assembly/pattern.c
  src/assembly/model.c src/assembly/prestress.c src/assembly/rotating.c
  src/assembly/stiffening.c src/assembly/probe.c src/assembly/surface_load.c
  src/assembly/mass_properties.c src/assembly/internal_force.c
  src/assembly/deflection_measures.c
  src/solver/modal.c src/solver/eig_lapack.c src/solver/eig_arpack.c src/solver/eig_cholmod.c
  src/solver/eig_split.c src/solver/modal_handle.c
  src/solver/mode_kind.c src/solver/integrator.c src/solver/full_order.c src/solver/scheme.c src/solver/iterate.c
  src/solver/effective.c src/solver/band_ldlt.c src/solver/linsolve_cholesky.c src/solver/linsolve_lu.c
  src/solver/operators.c src/solver/damping.c src/solver/loads.c src/solver/root_loads.c
  src/solver/periodic.c src/solver/sweep.c src/solver/reduced.c src/solver/reduced_basis.c src/solver/reduced_rotating.c src/solver/range_bound.c src/solver/static.c src/solver/internal_term.c
  src/solver/step_check.c src/solver/adaptive.c src/solver/stability.c
  src/aero/aero.c src/aero/coefficients.c src/aero/strips.c src/aero/quasi_steady.c
  src/aero/blade_element.c src/aero/pressure.c src/aero/reduced.c
  src/aero/wagner.c
  src/io/vtk.c src/io/pvd.c src/io/history.c src/io/wing_file.c src/io/planform.c src/io/motion_csv.c
  src/io/gmsh.c src/io/read_file.c src/io/lexer.c)
add_library(flapfe::flapfe ALIAS flapfe)
target_include_directories(flapfe
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(flapfe PRIVATE FLAPFE_BUILDING)
if(BUILD_SHARED_LIBS)
  target_compile_definitions(flapfe PUBLIC FLAPFE_SHARED)
endif()
target_compile_options(flapfe PRIVATE ${FLAPFE_WARNINGS})
target_link_libraries(flapfe PRIVATE PkgConfig::FLAPFE_LAPACKE PkgConfig::FLAPFE_BLAS
                      Threads::Threads m)
set(FLAPFE_PC_REQUIRES_PRIVATE "lapacke ${FLAPFE_BLAS_PC}")
if(FLAPFE_HAVE_ARPACK)
  target_compile_definitions(flapfe PRIVATE FLAPFE_HAVE_ARPACK)
  target_link_libraries(flapfe PRIVATE PkgConfig::FLAPFE_ARPACKPC)
  string(APPEND FLAPFE_PC_REQUIRES_PRIVATE " arpack")
endif()
set(FLAPFE_PC_LIBS_PRIVATE "")
if(FLAPFE_HAVE_CHOLMOD)
  target_compile_definitions(flapfe PRIVATE FLAPFE_HAVE_CHOLMOD)
  target_include_directories(flapfe PRIVATE ${FLAPFE_CHOLMOD_INCLUDE})
  target_link_libraries(flapfe PRIVATE ${FLAPFE_CHOLMOD_LIB})
  set(FLAPFE_PC_LIBS_PRIVATE "-lcholmod")
endif()
set_target_properties(flapfe PROPERTIES
  C_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME flapfe)

# ---- install --------------------------------------------------------------
install(TARGETS flapfe EXPORT flapfeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/flapfe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/flapfe/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapfe)
install(EXPORT flapfeTargets NAMESPACE flapfe::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapfe)
set(FLAPFE_CONFIG_STATIC 0)
if(NOT BUILD_SHARED_LIBS)
  set(FLAPFE_CONFIG_STATIC 1)
endif()
set(FLAPFE_WINGS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/flapfe/wings)
configure_package_config_file(cmake/flapfeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flapfeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapfe
  PATH_VARS FLAPFE_WINGS_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flapfeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flapfeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/flapfeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flapfe)
# the wing data, findable from the pkg-config file (wingsdir) and the CMake
# package (flapfe_WINGS_DIR)
install(DIRECTORY data/wings DESTINATION ${CMAKE_INSTALL_DATADIR}/flapfe
        FILES_MATCHING PATTERN "*.txt")
# the .pc file relative to its own directory (${pcfiledir}), so that
# cmake --install --prefix P works without configuring again
function(flapfe_pc_path var dir)
  if(IS_ABSOLUTE "${dir}")
    set(${var} "${dir}" PARENT_SCOPE)
  else()
    set(${var} "\${prefix}/${dir}" PARENT_SCOPE)
  endif()
endfunction()
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(FLAPFE_PC_PREFIX_REL "${CMAKE_INSTALL_PREFIX}")
  set(FLAPFE_PC_PREFIX_REL_ABS 1)
else()
  file(RELATIVE_PATH FLAPFE_PC_PREFIX_REL "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
  string(REGEX REPLACE "/$" "" FLAPFE_PC_PREFIX_REL "${FLAPFE_PC_PREFIX_REL}")
endif()
flapfe_pc_path(FLAPFE_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
flapfe_pc_path(FLAPFE_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
flapfe_pc_path(FLAPFE_PC_DATADIR "${CMAKE_INSTALL_DATADIR}/flapfe")
configure_file(pkgconfig/flapfe.pc.in ${CMAKE_CURRENT_BINARY_DIR}/flapfe.pc @ONLY)
if(FLAPFE_PC_PREFIX_REL_ABS)
  file(READ ${CMAKE_CURRENT_BINARY_DIR}/flapfe.pc _pc)
  string(REPLACE "\${pcfiledir}/${CMAKE_INSTALL_PREFIX}" "${CMAKE_INSTALL_PREFIX}" _pc "${_pc}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/flapfe.pc "${_pc}")
endif()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flapfe.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# API documentation from the headers (Doxygen, warnings as errors): the
# `doc` target, installed to share/doc/flapfe/html when it was built
find_program(FLAPFE_DOXYGEN doxygen)
if(FLAPFE_DOXYGEN)
  configure_file(doc/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc COMMAND ${FLAPFE_DOXYGEN} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                    COMMENT "API documentation (Doxygen) into ${CMAKE_CURRENT_BINARY_DIR}/doc/html")
endif()
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/doc/html DESTINATION ${CMAKE_INSTALL_DOCDIR}
        OPTIONAL)
# the manual's texts and the guide's host program, with or without Doxygen
install(FILES doc/guide.md doc/theory.md doc/main_job.md doc/examples.md doc/using.md
              doc/development.md doc/validation.md README.md CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES examples/hello_wing.c python/examples/insect_wing.py
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

if(FLAPFE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FLAPFE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLAPFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
