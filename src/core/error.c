/* The one table of messages for the MCP_ERR_* codes (mcp_strerror), kept
 * apart from every module that returns them so each code has one wording. */
#include "mcplan/domain.h"

#include "core/noalloc.h"

const char *mcp_strerror(int err) {
  switch (err) {
    case MCP_OK: return "ok";
    case MCP_ERR_ARG: return "bad argument";
    case MCP_ERR_ACTION: return "action index out of range";
    case MCP_ERR_STATE: return "invalid state (NaN, infinite or out of range)";
    case MCP_ERR_SIZE: return "buffer too small for the configuration";
    case MCP_ERR_CONFIG: return "invalid configuration";
    case MCP_ERR_IO: return "a file or system call failed";
    default: return "unknown error";
  }
}
