foreach(b modal transient sweep rom)
  add_executable(bench_${b} ${b}.c)
  target_link_libraries(bench_${b} PRIVATE flapfe::flapfe PkgConfig::FLAPFE_LAPACKE m)
  target_compile_options(bench_${b} PRIVATE ${FLAPFE_WARNINGS})
endforeach()
foreach(b sweep rom transient)
  target_compile_definitions(bench_${b} PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
# OpenBLAS on one thread, as the README's figures (its own threads would spin
# against the sweeps' and anything else on a small machine)
add_custom_target(bench DEPENDS bench_modal bench_transient bench_sweep bench_rom
  COMMAND ${CMAKE_COMMAND} -E env OPENBLAS_NUM_THREADS=1 $<TARGET_FILE:bench_modal>
  COMMAND ${CMAKE_COMMAND} -E env OPENBLAS_NUM_THREADS=1 $<TARGET_FILE:bench_transient>
  COMMAND ${CMAKE_COMMAND} -E env OPENBLAS_NUM_THREADS=1 $<TARGET_FILE:bench_sweep>
  COMMAND ${CMAKE_COMMAND} -E env OPENBLAS_NUM_THREADS=1 $<TARGET_FILE:bench_rom>
  COMMENT "Running the benchmarks")
