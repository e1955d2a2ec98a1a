/* Version agreement (SQLite's idiom) and the error-reporting contract. */
#include "test_util.h"

static void header_and_library_agree(void **state) {
  (void)state;
  assert_int_equal(flapfe_version_number(), FLAPFE_VERSION_NUMBER);
  assert_string_equal(flapfe_version_string(), FLAPFE_VERSION_STRING);
  char buf[32];
  snprintf(buf, sizeof buf, "%d.%d.%d", FLAPFE_VERSION_MAJOR, FLAPFE_VERSION_MINOR,
           FLAPFE_VERSION_PATCH);
  assert_string_equal(buf, FLAPFE_VERSION_STRING);
}

static void status_texts_are_static_and_distinct(void **state) {
  (void)state;
  assert_string_equal(flapfe_strerror(FLAPFE_OK), "success");
  assert_string_equal(flapfe_strerror(12345), "unknown status");
  /* Pinned values: changing one breaks every host that compiled against it. */
  assert_int_equal(FLAPFE_EINVAL, -1);
  assert_int_equal(FLAPFE_ENOMEM, -2);
  assert_int_equal(FLAPFE_EMESH, -3);
  assert_int_equal(FLAPFE_ECALLBACK, -7);
  assert_int_equal(FLAPFE_ERANGE, -12);
  assert_int_equal(FLAPFE_EPARSE, -13);
  for (int a = FLAPFE_EPARSE; a <= 0; ++a)
    for (int b = a + 1; b <= 0; ++b)
      assert_true(strcmp(flapfe_strerror(a), flapfe_strerror(b)) != 0);
}

static void detail_message_names_the_argument(void **state) {
  (void)state;
  assert_fails(flapfe_material_create_isotropic(1.0, 0.3, 1.0, NULL), FLAPFE_EINVAL,
               "'out'");
  /* A later success does not clear the detail. */
  flapfe_material *m = NULL;
  assert_ok(flapfe_material_create_isotropic(1.0, 0.3, 1.0, &m));
  assert_non_null(strstr(flapfe_last_error(), "'out'"));
  flapfe_material_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(header_and_library_agree),
      cmocka_unit_test(status_texts_are_static_and_distinct),
      cmocka_unit_test(detail_message_names_the_argument),
  };
  return cmocka_run_group_tests_name("version", tests, NULL, NULL);
}
