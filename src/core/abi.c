/* Public struct sizes for bindings (flapfe/abi.h). */
#include <string.h>

#include "flapfe/flapfe.h"

typedef struct struct_entry {
  const char *name;
  size_t size;
} struct_entry;

/* every public struct, by name (tests/test_abi.c checks the list against the
 * headers) */
static const struct_entry STRUCTS[] = {
    {"flapfe_aero_loads", sizeof(flapfe_aero_loads)},
    {"flapfe_aeroelastic_mode", sizeof(flapfe_aeroelastic_mode)},
    {"flapfe_allocator", sizeof(flapfe_allocator)},
    {"flapfe_blade_element_options", sizeof(flapfe_blade_element_options)},
    {"flapfe_cycle_peaks", sizeof(flapfe_cycle_peaks)},
    {"flapfe_deflection_measures", sizeof(flapfe_deflection_measures)},
    {"flapfe_flap_pitch", sizeof(flapfe_flap_pitch)},
    {"flapfe_gmsh_section", sizeof(flapfe_gmsh_section)},
    {"flapfe_harmonic", sizeof(flapfe_harmonic)},
    {"flapfe_integrator_options", sizeof(flapfe_integrator_options)},
    {"flapfe_mass_properties", sizeof(flapfe_mass_properties)},
    {"flapfe_modal_options", sizeof(flapfe_modal_options)},
    {"flapfe_model_options", sizeof(flapfe_model_options)},
    {"flapfe_motion_csv_options", sizeof(flapfe_motion_csv_options)},
    {"flapfe_mounting", sizeof(flapfe_mounting)},
    {"flapfe_periodic_options", sizeof(flapfe_periodic_options)},
    {"flapfe_planform_grid_options", sizeof(flapfe_planform_grid_options)},
    {"flapfe_planform_report", sizeof(flapfe_planform_report)},
    {"flapfe_pressure_point", sizeof(flapfe_pressure_point)},
    {"flapfe_reduced_options", sizeof(flapfe_reduced_options)},
    {"flapfe_reduced_report", sizeof(flapfe_reduced_report)},
    {"flapfe_region", sizeof(flapfe_region)},
    {"flapfe_rigid_state", sizeof(flapfe_rigid_state)},
    {"flapfe_root_loads", sizeof(flapfe_root_loads)},
    {"flapfe_stability_options", sizeof(flapfe_stability_options)},
    {"flapfe_stability_report", sizeof(flapfe_stability_report)},
    {"flapfe_static_options", sizeof(flapfe_static_options)},
    {"flapfe_static_stats", sizeof(flapfe_static_stats)},
    {"flapfe_step_control", sizeof(flapfe_step_control)},
    {"flapfe_step_stats", sizeof(flapfe_step_stats)},
    {"flapfe_thin_aerofoil_options", sizeof(flapfe_thin_aerofoil_options)},
    {"flapfe_wing_grid", sizeof(flapfe_wing_grid)},
    {"flapfe_wing_info", sizeof(flapfe_wing_info)},
    {"flapfe_wing_material", sizeof(flapfe_wing_material)},
};

size_t flapfe_struct_size(const char *name) {
  if (!name) return 0;
  for (size_t i = 0; i < sizeof STRUCTS / sizeof STRUCTS[0]; ++i)
    if (!strcmp(STRUCTS[i].name, name)) return STRUCTS[i].size;
  return 0;
}
