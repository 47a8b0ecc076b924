/* The library's version, one place: the Makefile's VERSION and every
 * program's --version read it. */
#ifndef MCPLAN_VERSION_H
#define MCPLAN_VERSION_H

#define MCP_VERSION "0.1.0"

#endif
