// SDO abort codes (CiA 301 §7.2.4.3.17, Table 22) that this server sends:
// declared, with when each is sent, in protocol/errors.yaml, and generated
// from it (SdoAbort in cdra_errors.h).
#ifndef CDRA_CANOPEN_SDO_ABORT_H_
#define CDRA_CANOPEN_SDO_ABORT_H_

#include "cdra/canopen/generated/cdra_errors.h"

#endif  // CDRA_CANOPEN_SDO_ABORT_H_
