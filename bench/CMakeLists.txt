foreach(b modal transient)
  add_executable(bench_${b} ${b}.c)
  target_link_libraries(bench_${b} PRIVATE flapfe::flapfe PkgConfig::FLAPFE_LAPACKE m)
  target_compile_options(bench_${b} PRIVATE ${FLAPFE_WARNINGS})
endforeach()
add_custom_target(bench DEPENDS bench_modal bench_transient
  COMMAND bench_modal
  COMMAND bench_transient
  COMMENT "Running the benchmarks")
