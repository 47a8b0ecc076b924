/* The world as an LCM node (mcplan-sim's body). Its interface is public:
 * mcplan/lcm.h (mlcm_snode_cfg, mlcm_sresult, mlcm_snode_*), which
 * describes the cycle and the one-planner rule. */
#ifndef MCPLAN_LCM_SNODE_H
#define MCPLAN_LCM_SNODE_H

#include "lcm/msg.h"
#include "mcplan/lcm.h"

#endif
