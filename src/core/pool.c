/* The node pool: every tree node of a planner and its state in one
 * caller-owned buffer, children in blocks, a free list for the blocks a
 * kept subtree gives back. Running out is a status (-1) the search
 * handles, never an allocation or a crash (pool.h). */
#include "core/pool.h"

#include <string.h>

#include "core/noalloc.h"

static size_t align16(size_t n) { return (n + 15u) & ~(size_t)15u; }

int mcp_pool_capacity(int max_nodes, int n_actions) {
  if (n_actions < 1 || max_nodes < 1 + n_actions) return 0;
  return 1 + (max_nodes - 1) / n_actions * n_actions;
}

size_t mcp_pool_bytes(int cap, size_t state_size) {
  if (cap <= 0) return 0;
  return align16(sizeof(mcp_node) * (size_t)cap) +
         align16(state_size) * (size_t)cap;
}

void mcp_pool_lay(mcp_pool *pl, void *mem, int cap, int n_actions,
                  size_t state_size) {
  memset(pl, 0, sizeof *pl);
  pl->cap = cap;
  pl->n_actions = n_actions;
  pl->stride = align16(state_size);
  pl->node = mem;
  pl->state = cap > 0 ? (unsigned char *)mem + align16(sizeof(mcp_node) * (size_t)cap)
                      : NULL;
  mcp_pool_clear(pl);
}

void mcp_pool_clear(mcp_pool *pl) {
  pl->used = 0;
  pl->bump = 1;
  pl->free_head = -1;
}

static void node_fresh(mcp_node *n, int parent, int action, int depth) {
  n->parent = parent;
  n->child = -1;
  n->visits = 0;
  n->vvisits = 0;
  n->tried = 0;
  n->slot = -1;
  n->depth = (short)depth;
  n->action = (signed char)action;
  n->flags = 0;
  n->value = 0.0;
  memset(&n->seg, 0, sizeof n->seg);
}

int mcp_pool_root(mcp_pool *pl) {
  if (pl->cap < 1) return -1;
  mcp_pool_clear(pl);
  node_fresh(&pl->node[0], -1, -1, 0);
  pl->used = 1;
  if (pl->high_water < 1) pl->high_water = 1;
  return 0;
}

int mcp_pool_block(mcp_pool *pl, int parent) {
  int first;
  if (pl->free_head >= 0) {
    first = pl->free_head;
    pl->free_head = pl->node[first].child;
  } else if (pl->bump + pl->n_actions <= pl->cap) {
    first = pl->bump;
    pl->bump += pl->n_actions;
  } else {
    return -1;
  }
  int depth = pl->node[parent].depth + 1;
  for (int a = 0; a < pl->n_actions; a++)
    node_fresh(&pl->node[first + a], parent, a, depth);
  pl->node[parent].child = first;
  pl->used += pl->n_actions;
  if (pl->used > pl->high_water) pl->high_water = pl->used;
  return first;
}

void mcp_pool_release(mcp_pool *pl, int first) {
  /* A freed block's first node links the free list through `child`. */
  pl->node[first].child = pl->free_head;
  pl->free_head = first;
  pl->used -= pl->n_actions;
}
