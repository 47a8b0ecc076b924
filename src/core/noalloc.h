/* Included last by every .c in src/core and src/planners: planning code
 * works in the caller's buffer only, so any allocator call there is a
 * compile error rather than a test failure. */
#ifndef MCPLAN_CORE_NOALLOC_H
#define MCPLAN_CORE_NOALLOC_H

#pragma GCC poison malloc calloc realloc free strdup strndup aligned_alloc

#endif
