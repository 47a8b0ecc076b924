/* The library's version, one place: programs print it for --version and a
 * user's code can test it at compile time. MCP_VERSION must match VERSION
 * in the Makefile (the pkg-config files carry that one). */
#ifndef MCPLAN_VERSION_H
#define MCPLAN_VERSION_H

#define MCP_VERSION_MAJOR 0
#define MCP_VERSION_MINOR 1
#define MCP_VERSION_PATCH 0
#define MCP_VERSION "0.1.0"

#endif
