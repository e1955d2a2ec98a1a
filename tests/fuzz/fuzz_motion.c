/*
 * libFuzzer target for the motion CSV parser (flapfe_kinematics_parse_csv):
 * any input must end in a status, never a crash, a leak or undefined
 * behaviour; a motion that parses is evaluated once inside and once outside
 * its table. Built and run by scripts/fuzz.sh.
 */
#include <stddef.h>
#include <stdint.h>

#include <flapfe/flapfe.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  flapfe_motion_csv_options o = FLAPFE_MOTION_CSV_OPTIONS_INIT;
  /* the ends from the first byte */
  o.ends = size ? data[0] % 3 : 0;
  flapfe_kinematics *k = NULL;
  if (flapfe_kinematics_parse_csv((const char *)data, size, &o, &k) == FLAPFE_OK) {
    flapfe_rigid_state s;
    (void)flapfe_kinematics_eval(k, 0.001, &s);
    (void)flapfe_kinematics_eval(k, -1e9, &s);
    flapfe_kinematics_free(k);
  }
  return 0;
}
