/* Node pool: every tree node of a planner in one caller-owned buffer.
 *
 * Slot 0 is the root. The other slots come in blocks of n_actions: a
 * node's children are allocated together, lazily, the first time one of
 * them is simulated, and child `a` of a node is slot `child + a`. Each slot
 * owns one state in a flat arena (state_size bytes rounded up to 16). A
 * block that cannot be had is a status (-1), never a crash; freed blocks
 * (a planner that keeps a subtree across cycles) go on a free list. */
#ifndef MCPLAN_CORE_POOL_H
#define MCPLAN_CORE_POOL_H

#include <stddef.h>

#include "mcplan/domain.h"

enum {
  MCP_NODE_SIM = 1,      /* segment simulated, state valid */
  MCP_NODE_TERMINAL = 2, /* segment reached a terminal state */
  MCP_NODE_CLOSED = 4,   /* the subtree is enumerated: nothing new below */
  MCP_NODE_TAKEN = 8     /* a rollout of the running batch starts here */
};

typedef struct mcp_node {
  int parent; /* -1 for the root */
  int child;  /* first slot of the children block, -1 = none yet */
  int visits;
  int vvisits; /* virtual visits: selections of the running batch
                       through here, for planners that select by visits */
  int tried;   /* children simulated */
  int slot;    /* the planner's own index of the node (a list
                       position, say); -1 = none */
  short depth;
  signed char action; /* action of the segment ending here, -1 = root */
  unsigned char flags;
  double value;     /* sum of the plan rewards backed up through here */
  mcp_features seg; /* reward features of the segment ending here */
} mcp_node;

typedef struct mcp_pool {
  mcp_node *node;
  unsigned char *state;
  size_t stride;
  int cap; /* usable slots: 1 + blocks * n_actions */
  int n_actions;
  int used;
  int high_water; /* most slots ever used since mcp_pool_lay */
  int bump;       /* first never-allocated slot */
  int free_head;  /* first slot of a freed block, -1 = none */
} mcp_pool;

/* Usable slots for a requested count (rounded down to whole blocks);
 * 0 if fewer than a root and one block. */
int mcp_pool_capacity(int max_nodes, int n_actions);
/* Bytes for `cap` usable slots (nodes and states, 16-byte aligned). */
size_t mcp_pool_bytes(int cap, size_t state_size);
/* Lay the pool into `mem` (16-byte aligned, mcp_pool_bytes long). */
void mcp_pool_lay(mcp_pool *pl, void *mem, int cap, int n_actions,
                  size_t state_size);
/* Free everything, then take slot 0 as a fresh root (depth 0). */
int mcp_pool_root(mcp_pool *pl);
/* Allocate `parent`'s children block (fresh, unsimulated nodes); returns
 * its first slot, or -1 when the pool is full. */
int mcp_pool_block(mcp_pool *pl, int parent);
/* Return the block starting at `first` to the free list. */
void mcp_pool_release(mcp_pool *pl, int first);
/* Free every slot (keeps the high-water mark). */
void mcp_pool_clear(mcp_pool *pl);

static inline void *mcp_pool_state(const mcp_pool *pl, int i) {
  return pl->state + (size_t)i * pl->stride;
}

#endif
