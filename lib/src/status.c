/* status.c - names of adse status codes (for logs and test messages). */
#include "adse/status.h"

const char *adse_status_str(adse_status_t s)
{
    switch (s) {
    case ADSE_OK: return "ADSE_OK";
    case ADSE_E_PARAM: return "ADSE_E_PARAM";
    case ADSE_E_DT: return "ADSE_E_DT";
    case ADSE_E_VEL_NONFINITE: return "ADSE_E_VEL_NONFINITE";
    case ADSE_E_BEARING_NONFINITE: return "ADSE_E_BEARING_NONFINITE";
    case ADSE_E_BEARING_ZERO: return "ADSE_E_BEARING_ZERO";
    case ADSE_E_BEARING_NORM: return "ADSE_E_BEARING_NORM";
    case ADSE_E_UNKNOWN_ID: return "ADSE_E_UNKNOWN_ID";
    case ADSE_E_FRAME_TIME: return "ADSE_E_FRAME_TIME";
    case ADSE_E_COUNT: return "ADSE_E_COUNT";
    case ADSE_E_DUPLICATE: return "ADSE_E_DUPLICATE";
    case ADSE_E_MSG_NONFINITE: return "ADSE_E_MSG_NONFINITE";
    case ADSE_E_MSG_BEARING: return "ADSE_E_MSG_BEARING";
    case ADSE_E_MSG_STALE: return "ADSE_E_MSG_STALE";
    case ADSE_E_MSG_FIELD: return "ADSE_E_MSG_FIELD";
    case ADSE_E_STATE: return "ADSE_E_STATE";
    case ADSE_E_VEL_RANGE: return "ADSE_E_VEL_RANGE";
    case ADSE_E_MSG_RANGE: return "ADSE_E_MSG_RANGE";
    case ADSE_W_DEGENERATE: return "ADSE_W_DEGENERATE";
    case ADSE_W_CLAMPED: return "ADSE_W_CLAMPED";
    case ADSE_W_RESUMED: return "ADSE_W_RESUMED";
    case ADSE_W_STALE: return "ADSE_W_STALE";
    }
    return "ADSE_(unknown status)";
}
