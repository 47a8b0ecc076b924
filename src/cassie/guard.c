#include "cassie/guard.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Per thread: rollouts run on worker threads, each with its own mjData. */
static _Thread_local jmp_buf *armed;
static _Thread_local char last[160];
static void (*chained)(const char *);

static void on_error(const char *msg) {
  if (armed) {
    snprintf(last, sizeof last, "%s", msg ? msg : "");
    longjmp(*armed, 1);
  }
  if (chained) chained(msg);
  /* a handler that returns would let MuJoCo carry on in a broken state */
  fprintf(stderr, "MuJoCo error: %s\n", msg ? msg : "");
  abort();
}

void cas_guard_install(void) {
  if (mju_user_error == on_error) return;
  chained = mju_user_error;
  mju_user_error = on_error;
}

jmp_buf *cas_guard_arm(jmp_buf *jb) {
  jmp_buf *outer = armed;
  armed = jb;
  return outer;
}

void cas_guard_disarm(jmp_buf *outer) { armed = outer; }

void cas_guard_recover(mjData *d) {
  if (d) d->pstack = 0;
}

const char *cas_guard_message(void) { return last; }
