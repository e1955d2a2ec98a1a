foreach(b modal transient sweep rom)
  add_executable(bench_${b} ${b}.c)
  target_link_libraries(bench_${b} PRIVATE flapfe::flapfe PkgConfig::FLAPFE_LAPACKE m)
  target_compile_options(bench_${b} PRIVATE ${FLAPFE_WARNINGS})
endforeach()
foreach(b sweep rom transient)
  target_compile_definitions(bench_${b} PRIVATE FLAPFE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
add_custom_target(bench DEPENDS bench_modal bench_transient bench_sweep bench_rom
  COMMAND bench_modal
  COMMAND bench_transient
  COMMAND bench_sweep
  COMMAND bench_rom
  COMMENT "Running the benchmarks")
