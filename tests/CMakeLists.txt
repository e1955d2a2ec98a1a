pkg_check_modules(FLAPFE_CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(FLAPFE_ELEMENT_SOURCES
  ${PROJECT_SOURCE_DIR}/src/element/gauss.c
  ${PROJECT_SOURCE_DIR}/src/element/section.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_shape.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_matrices.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_inertia.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_geometric.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_vonkarman_tab.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_vonkarman.c
  ${PROJECT_SOURCE_DIR}/src/element/bfs_vonkarman_viscous.c)

function(flapfe_test name)
  add_executable(test_${name} test_${name}.c ${ARGN})
  target_link_libraries(test_${name} PRIVATE flapfe::flapfe PkgConfig::FLAPFE_CMOCKA
                        PkgConfig::FLAPFE_LAPACKE m)
  target_compile_options(test_${name} PRIVATE ${FLAPFE_WARNINGS})
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;FLAPFE_REFERENCE_DIR=${PROJECT_SOURCE_DIR}/../shared/reference")
endfunction()

flapfe_test(version)
flapfe_test(abi)
target_compile_definitions(test_abi PRIVATE FLAPFE_INCLUDE_DIR="${PROJECT_SOURCE_DIR}/include")
flapfe_test(material)
flapfe_test(mesh)
flapfe_test(element ${FLAPFE_ELEMENT_SOURCES})
flapfe_test(vonkarman ${FLAPFE_ELEMENT_SOURCES})
flapfe_test(vonkarman_damping ${FLAPFE_ELEMENT_SOURCES})
flapfe_test(iterate ${PROJECT_SOURCE_DIR}/src/solver/iterate.c)
flapfe_test(band_ldlt ${PROJECT_SOURCE_DIR}/src/solver/band_ldlt.c
  ${PROJECT_SOURCE_DIR}/src/assembly/band.c)
target_link_libraries(test_band_ldlt PRIVATE PkgConfig::FLAPFE_BLAS)
flapfe_test(model)
flapfe_test(static)
flapfe_test(bad_inputs)
flapfe_test(pins)
flapfe_test(wagner_distance ${PROJECT_SOURCE_DIR}/src/aero/wagner.c ${PROJECT_SOURCE_DIR}/src/core/alloc.c
  ${PROJECT_SOURCE_DIR}/src/core/error.c)
set_tests_properties(bad_inputs PROPERTIES TIMEOUT 120) # a crawling solve fails, not hangs
flapfe_test(vk_dynamics)
flapfe_test(vk_damping)
flapfe_test(vk_reference)
target_compile_definitions(test_vk_reference PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
flapfe_test(modal)
flapfe_test(kinematics)
flapfe_test(rotating)
flapfe_test(integrator)
flapfe_test(time_accuracy)
flapfe_test(loads)
flapfe_test(aero)
flapfe_test(air)
flapfe_test(unsteady)
flapfe_test(stability)
flapfe_test(tangent_modes)
flapfe_test(wing)
flapfe_test(closed_forms)
flapfe_test(refusals)
flapfe_test(catalogue)
flapfe_test(sweep)
flapfe_test(alloc_faults)
target_compile_definitions(test_alloc_faults PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_definitions(test_wing PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
flapfe_test(reduced)
flapfe_test(planform)
flapfe_test(motion_csv)
flapfe_test(gmsh)
flapfe_test(mounting)
# Gmsh files made by the real gmsh from tests/gmsh/*.geo (a fixture); without
# gmsh on the machine those tests are skipped (CI installs it).
find_program(FLAPFE_GMSH_EXE gmsh)
if(FLAPFE_GMSH_EXE)
  set(FLAPFE_GMSH_OUT ${CMAKE_CURRENT_BINARY_DIR}/gmsh_files)
  add_test(NAME gmsh_files COMMAND ${CMAKE_COMMAND} -DGMSH=${FLAPFE_GMSH_EXE}
           -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/gmsh -DOUT=${FLAPFE_GMSH_OUT}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/gmsh/generate.cmake)
  set_tests_properties(gmsh_files PROPERTIES FIXTURES_SETUP gmsh_files)
  set_tests_properties(gmsh PROPERTIES FIXTURES_REQUIRED gmsh_files)
  target_compile_definitions(test_gmsh PRIVATE FLAPFE_GMSH_DIR="${FLAPFE_GMSH_OUT}"
                             FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  message(STATUS "flapfe: gmsh found, test_gmsh reads meshes it makes")
else()
  target_compile_definitions(test_gmsh PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  message(STATUS "flapfe: gmsh not found, test_gmsh skips the Gmsh-made meshes")
endif()
target_compile_definitions(test_reduced PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
flapfe_test(threads)
target_link_libraries(test_threads PRIVATE Threads::Threads)

if(BUILD_SHARED_LIBS)
  add_test(NAME exports
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:flapfe>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.cmake)
endif()
if(TARGET plate_modes)
  add_test(NAME example_plate_mesh COMMAND plate_mesh)
  set_tests_properties(example_plate_mesh PROPERTIES
    PASS_REGULAR_EXPRESSION "nodes 231 elements 200 clamped 11")
  # (not under the sanitizers: the von Karman run takes 4 min there; the
  # release builds run it, and its calls are the main job's, which the
  # sanitized tests cover)
  if(NOT FLAPFE_SANITIZE)
    add_test(NAME example_hello_wing COMMAND hello_wing)
    set_tests_properties(example_hello_wing PROPERTIES
      PASS_REGULAR_EXPRESSION "mode 1: +22\\.9[0-9] Hz.*cycle 4 at 10 Hz: peak root shear Fz 0\\.[0-9]+ N.*largest slope 0\\.[0-9]+ rad: (within|beyond) the von Karman")
  endif()
  add_test(NAME example_custom_motion COMMAND custom_motion 10)
  set_tests_properties(example_custom_motion PROPERTIES
    PASS_REGULAR_EXPRESSION "total \\(reactions\\)")
  add_test(NAME example_flap_aero
    COMMAND flap_aero --nx 8 --ny 4 --cycles 1 --dt 5e-4 --csv)
  set_tests_properties(example_flap_aero PROPERTIES
    PASS_REGULAR_EXPRESSION "t,theta,beta,Fx,Fy,Fz,Mx,My,Mz,lift,power")
  # the lagged lift's transfer function at k = 0.5: Jones' C = 0.590031 - 0.162686i
  add_test(NAME example_unsteady_strip COMMAND unsteady_strip --k 0.5 --steps 300 --csv)
  set_tests_properties(example_unsteady_strip PROPERTIES
    PASS_REGULAR_EXPRESSION "k,C_re,C_im.*0\\.5,0\\.5900[0-9]*,-0\\.1626")
  # the plate wing of tests/test_stability.c: flutter at 182.435 m/s, 110.46 Hz
  add_test(NAME example_aeroelastic_stability COMMAND aeroelastic_stability)
  set_tests_properties(example_aeroelastic_stability PROPERTIES
    PASS_REGULAR_EXPRESSION "no divergence up to 300 m/s.*flutter at 182\\.43[0-9]* m/s, 110\\.4")
  add_test(NAME example_insect_wing_modes COMMAND insect_wing --csv)
  set_tests_properties(example_insect_wing_modes PROPERTIES
    PASS_REGULAR_EXPRESSION "mode,freq_hz,kind.*1,22\\.9[0-9]*,spanwise bending.*3,67\\.[0-9]*,panel")
  add_test(NAME example_insect_wing_reduced
    COMMAND insect_wing --reduced --freqs 9.07,11.6 --out ${CMAKE_CURRENT_BINARY_DIR}/insect_wing_reduced)
  set_tests_properties(example_insect_wing_reduced PROPERTIES
    PASS_REGULAR_EXPRESSION "Periodic cycle.*At 11\\.6 Hz: harmonics")
  add_test(NAME example_planform COMMAND planform --out ${CMAKE_CURRENT_BINARY_DIR}/planform_out)
  set_tests_properties(example_planform PROPERTIES
    PASS_REGULAR_EXPRESSION "^cells 311 aluminium 77 mylar 234\n.*same cells, 0 elements.*the same mesh, bit for bit.*mode 4: 75\\.29")
  add_test(NAME examples_csv
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_example_csv.sh $<TARGET_FILE_DIR:plate_modes>)
  add_test(NAME examples_help
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_example_help.sh $<TARGET_FILE_DIR:plate_modes>)
endif()

# The Python bindings (python/): their pytest suite over this build's shared
# library, where a Python 3 with numpy and pytest is found (Debian's
# /usr/bin/python3 first: python3-numpy, python3-pytest); skipped, and said
# so, where not, for a static build (a binding loads a shared object) and for
# the sanitizer builds (their runtime cannot be loaded into python3).
find_program(FLAPFE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FLAPFE_PYTHON3)
  find_program(FLAPFE_PYTHON3 NAMES python3)
endif()
set(FLAPFE_PYTEST_OK FALSE)
if(FLAPFE_PYTHON3 AND BUILD_SHARED_LIBS AND NOT FLAPFE_SANITIZE AND NOT FLAPFE_SANITIZE_THREAD)
  execute_process(COMMAND ${FLAPFE_PYTHON3} -c "import numpy, pytest"
                  RESULT_VARIABLE flapfe_py_rc OUTPUT_QUIET ERROR_QUIET)
  if(flapfe_py_rc EQUAL 0)
    set(FLAPFE_PYTEST_OK TRUE)
  endif()
endif()
if(FLAPFE_PYTEST_OK)
  add_test(NAME python
    COMMAND ${FLAPFE_PYTHON3} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set(flapfe_py_env "FLAPFE_LIBRARY=$<TARGET_FILE:flapfe>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python;OPENBLAS_NUM_THREADS=1")
  if(FLAPFE_BUILD_EXAMPLES)
    list(APPEND flapfe_py_env "FLAPFE_EXAMPLES=$<TARGET_FILE_DIR:insect_wing>")
  endif()
  set_tests_properties(python PROPERTIES ENVIRONMENT "${flapfe_py_env}")
else()
  message(STATUS "flapfe: the Python bindings' tests are skipped (a shared build and a python3 "
                 "with numpy and pytest are needed: apt-get install python3-numpy python3-pytest)")
endif()
