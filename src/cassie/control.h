/* Cassie's blind-walking controller: a clock-driven gait with H-LIP foot
 * placement.
 * Private to src/cassie/. */
#ifndef CASSIE_CONTROL_H
#define CASSIE_CONTROL_H

#include <stddef.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"

/* Leg joints in the order the controller uses them. */
enum { CAS_J_ROLL = 0,
       CAS_J_YAW,
       CAS_J_PITCH,
       CAS_J_KNEE,
       CAS_J_SHIN,
       CAS_J_TARSUS,
       CAS_J_FOOT,
       CAS_J_N };
/* Actuated joints (one motor each): roll, yaw, pitch, knee, foot. */
enum { CAS_M_N = 5 };

typedef struct cas_leg {
  int jnt[CAS_J_N];  /* joint ids */
  int dof[CAS_J_N];  /* dof addresses */
  int qadr[CAS_J_N]; /* qpos addresses */
  int act[CAS_M_N];  /* actuator ids: roll, yaw, pitch, knee, foot */
  int site;          /* foot point */
  int foot_body;
  double side; /* +1 left, -1 right */
} cas_leg;

typedef struct cas_gains {
  double height;             /* pelvis height target, m */
  double kp_z, kd_z;         /* stance leg force for height, N/m, N s/m */
  double kp_roll, kd_roll;   /* stance hip torque for pelvis roll */
  double kp_pitch, kd_pitch; /* ... pitch */
  double kp_yaw, kd_yaw;     /* ... heading */
  double kp_swing, kd_swing; /* swing foot task space, N/m, N s/m */
  double kp_swing_yaw, kd_swing_yaw;
  double kp_foot, kd_foot;       /* foot levelling, N m/rad */
  double ki_place_x, ki_place_y; /* integral of velocity error, 1/s */
  double hlip;                   /* fraction of the H-LIP deadbeat correction */
  double lat_drift;              /* sideways drift of the nominal foot, 1 */
  double max_step;               /* foot ahead/behind the centre of mass, m */
  double min_width, max_width;   /* foot beside the centre of mass, m */
  double width;                  /* nominal half step width, m */
  double clearance;              /* swing apex above the floor, m */
  double blend;                  /* fraction of the step to hand over load */
  double early, late;            /* touch-down window around the period end */
  double cmd_tau;                /* command filter time constant, s */
  double pitch_ref;              /* pelvis pitch target, rad */
} cas_gains;

typedef struct cas_ctrl_cfg {
  cas_leg leg[2];
  int pelvis_body;
  int nv;
  double mass, gravity;
  double dt;          /* controller period, s */
  double foot_dir[3]; /* heel-to-toe in the foot frame */
  double foot_z;      /* foot point height when standing, m */
  cas_gains g;
} cas_ctrl_cfg;

/* Everything the controller carries from one update to the next. */
typedef struct cas_ctrl_state {
  double t_step;      /* time into the current step, s */
  double period;      /* this step's period, s */
  double cmd[3];      /* filtered vx, vy, yaw rate commands */
  double yaw_des;     /* integrated heading target, rad */
  double verr_int[2]; /* integral of the velocity error, heading frame, m */
  double swing0[3];   /* swing foot position at lift-off, world */
  int stance;         /* 0: left foot in stance, 1: right */
  int pad;
} cas_ctrl_state;

/* Resolve names in `m` and set default gains. Returns MCP_OK or
 * MCP_ERR_CONFIG with a reason in `why`. */
int cas_ctrl_cfg_init(cas_ctrl_cfg *c, const mjModel *m, double dt,
                      char *why, size_t n);
/* Start state for the pose in `d` (kinematics computed). */
void cas_ctrl_reset(const cas_ctrl_cfg *c, cas_ctrl_state *s,
                    const mjData *d);
/* One controller update: reads d (after mj_step1), writes d->ctrl.
 * `jac` is scratch of 12 * nv doubles. */
void cas_ctrl_update(const cas_ctrl_cfg *c, cas_ctrl_state *s,
                     const double *params, const mjModel *m, mjData *d,
                     double *jac);

/* The action table. */
extern const char *const cas_action_names[CAS_N_ACTIONS];
extern const double cas_action_table[CAS_N_ACTIONS][CAS_N_PARAMS];

#endif
