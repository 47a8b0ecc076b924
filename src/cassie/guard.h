/* Surviving MuJoCo's fatal errors (private to src/cassie).
 *
 * MuJoCo reports a state it cannot simulate (a contact frame it cannot
 * build, say) through mju_error, whose default handler waits for Enter and
 * exits the process. A planner daemon must survive any state a message can
 * carry, so every entry into MuJoCo from the Cassie domain arms a jump
 * point on its own thread, and the error becomes MCP_ERR_STATE. Outside an
 * armed section the error goes to the handler that was installed before
 * ours, or aborts with the message. */
#ifndef MCPLAN_CASSIE_GUARD_H
#define MCPLAN_CASSIE_GUARD_H

#include <setjmp.h>

#include <mujoco/mujoco.h>

/* Installs the handler once per process (idempotent). */
void cas_guard_install(void);

/* Arms `jb` on this thread and returns the jump point it replaces, which
 * cas_guard_disarm puts back (so sections nest). Call setjmp(jb) in the
 * caller's own frame right after arming. */
jmp_buf *cas_guard_arm(jmp_buf *jb);
void cas_guard_disarm(jmp_buf *outer);

/* After a jump: puts the data's scratch stack back (MuJoCo left it
 * marked) so the next call starts clean. */
void cas_guard_recover(mjData *d);

/* The message of this thread's last trapped error ("" if none). */
const char *cas_guard_message(void);

#endif
