/* Portable states a domain's import must refuse (tests/test_*_portable.c):
 * each a good one with one thing changed, and what was changed. */
#ifndef MCPLAN_TEST_PORTABLE_H
#define MCPLAN_TEST_PORTABLE_H

#include "mcplan/portable.h"

#define TPORT_MAX_BAD 24

typedef struct tport_bads {
  int n;
  struct {
    const char *what;
    mcp_portable p;
  } bad[TPORT_MAX_BAD];
} tport_bads;

/* Add to `list` a copy of `good` changed by `stmt`, in which the copy is
 * `q` (a pointer), named `name`. */
#define TPORT_BAD(list, good, name, stmt)          \
  do {                                             \
    assert_true((list)->n < TPORT_MAX_BAD);        \
    (list)->bad[(list)->n].what = name;            \
    (list)->bad[(list)->n].p = good;               \
    {                                              \
      mcp_portable *q = &(list)->bad[(list)->n].p; \
      stmt;                                        \
    }                                              \
    (list)->n++;                                   \
  } while (0)

#endif
