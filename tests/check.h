/* The CHECK macros of the C and C++ tests (c_api_test, dlopen_test, log_version_test,
 * handle_validation_test, concurrency_test): a failed check is counted and printed with its
 * line, the test goes on, and check_summary() gives the exit code. A multithreaded test
 * defines CHECK_LOCK()/CHECK_UNLOCK() before including this header. Plain C99 that also
 * compiles as C++. */
#ifndef TETMESH_TESTS_CHECK_H_
#define TETMESH_TESTS_CHECK_H_

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tetmesh.h"

#ifndef CHECK_LOCK
#define CHECK_LOCK()
#define CHECK_UNLOCK()
#endif

static int g_failures = 0;
static int g_checks = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    const int ok_ = (cond) ? 1 : 0;                                            \
    CHECK_LOCK();                                                              \
    ++g_checks;                                                                \
    if (!ok_) {                                                                \
      ++g_failures;                                                            \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                          \
    CHECK_UNLOCK();                                                            \
  } while (0)

/* A call that must return TETMESH_OK. */
#define CHECK_OK(call)                                                                        \
  do {                                                                                        \
    const tetmesh_status s_ = (call);                                                         \
    CHECK_LOCK();                                                                             \
    ++g_checks;                                                                               \
    if (s_ != TETMESH_OK) {                                                                   \
      ++g_failures;                                                                           \
      fprintf(stderr, "%s:%d: %s returned %d (%s): %s\n", __FILE__, __LINE__, #call, (int)s_, \
              tetmesh_status_string(s_), tetmesh_last_error());                               \
    }                                                                                         \
    CHECK_UNLOCK();                                                                           \
  } while (0)

/* A call that must fail with `expected` and leave a message containing `part` ("" for any
 * non-empty message). */
#define CHECK_FAILS_WITH(call, expected, part)                                                \
  do {                                                                                        \
    const tetmesh_status s_ = (call);                                                         \
    const char* m_ = tetmesh_last_error();                                                    \
    CHECK_LOCK();                                                                             \
    ++g_checks;                                                                               \
    if (s_ != (expected) || m_ == NULL || m_[0] == '\0' || strstr(m_, (part)) == NULL) {      \
      ++g_failures;                                                                           \
      fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d with '%s'; message '%s'\n",    \
              __FILE__, __LINE__, #call, (int)s_, tetmesh_status_string(s_), (int)(expected), \
              (part), m_ ? m_ : "(null)");                                                    \
    } else if (getenv("TETMESH_TEST_VERBOSE")) {                                              \
      printf("  expected failure: %s\n", m_);                                                 \
    }                                                                                         \
    CHECK_UNLOCK();                                                                           \
  } while (0)

#define CHECK_FAILS(call, expected) CHECK_FAILS_WITH(call, expected, "")

/* Prints "<name>: N checks, M failures" and returns the exit code. */
static inline int check_summary(const char* name) {
  printf("%s: %d checks, %d failures\n", name, g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}

#endif /* TETMESH_TESTS_CHECK_H_ */
