#include "wham/status.h"

const char *wham_status_str(wham_status st) {
  switch (st) {
    case WHAM_OK: return "ok";
    case WHAM_ERR_INVALID_ARG: return "invalid argument";
    case WHAM_ERR_NO_MEMORY: return "out of memory";
    case WHAM_ERR_SINGULAR: return "singular matrix";
    case WHAM_ERR_IO: return "input/output error";
    case WHAM_ERR_PARSE: return "parse error";
    case WHAM_ERR_INVALID_SCENE: return "invalid scene";
    case WHAM_ERR_NUMERIC: return "non-finite value";
    case WHAM_ERR_INFEASIBLE: return "infeasible";
    case WHAM_ERR_SOLVER: return "solver failure";
    case WHAM_ERR_LIMIT: return "capacity exceeded";
  }
  return "unknown status";
}
