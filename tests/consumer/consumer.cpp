// C++ consumer: the public headers compile as C++ and link with C linkage.
#include <cstdio>
#include <flapfe/flapfe.h>

int main() {
  flapfe_material *m = nullptr;
  int st = flapfe_material_create_isotropic(70e9, 0.3, 3000, &m);
  std::printf("consumer++: flapfe %s, status %d (%s)\n", flapfe_version_string(), st,
              flapfe_strerror(st));
  flapfe_material_free(m);
  return st != 0;
}
