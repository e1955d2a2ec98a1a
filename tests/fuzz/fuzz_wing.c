/*
 * libFuzzer target for the wing grid parser (flapfe_wing_parse): any input
 * must end in a status, never a crash, a leak or undefined behaviour.
 * Built and run by .ci/run with clang -fsanitize=fuzzer,address,undefined.
 */
#include <stddef.h>
#include <stdint.h>

#include <flapfe/flapfe.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  flapfe_mesh *mesh = NULL;
  flapfe_wing_info info;
  /* refinement from the first byte, kept small so a run stays fast */
  const unsigned refine = size ? 1u + data[0] % 3u : 1u;
  if (flapfe_wing_parse((const char *)data, size, refine, NULL, 0, &mesh, &info) == FLAPFE_OK)
    flapfe_mesh_free(mesh);
  return 0;
}
