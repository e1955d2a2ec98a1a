# Meshes the .geo files of tests/gmsh with Gmsh into MSH 2.2 and 4.1 files
# for test_gmsh (run as the ctest fixture "gmsh_files"):
#   cmake -DGMSH=<gmsh> -DSRC=<tests/gmsh> -DOUT=<dir> -P generate.cmake
file(MAKE_DIRECTORY ${OUT})
foreach(geo plate split triangles)
  foreach(ver 22 41)
    execute_process(COMMAND ${GMSH} -2 -format msh${ver} ${SRC}/${geo}.geo -o ${OUT}/${geo}_${ver}.msh
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
    if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/${geo}_${ver}.msh)
      message(FATAL_ERROR "gmsh failed on ${geo}.geo (msh${ver}): ${err}")
    endif()
  endforeach()
endforeach()
message(STATUS "gmsh: meshed plate, split, triangles in MSH 2.2 and 4.1 into ${OUT}")
