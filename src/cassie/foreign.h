/* Cassie models not written for mcplan (docs/cassie-world-model.md).
 *
 * models/cassie.xml has a structure the fast step relies on: predefined
 * contact pairs, a floor named "floor", a reserved pool of box geoms
 * ("barrier0".."barrier63", the static tail of the geom list), named soles
 * and the controller's foot sites. A model from elsewhere (MuJoCo
 * Menagerie's agility_cassie) has none of that, and MuJoCo 2.2 has no
 * model-editing API. cas_model_load therefore edits the MJCF text before
 * MuJoCo compiles it (through a virtual file, so nothing is written to
 * disk and the model's own directory still resolves its assets): it adds
 * what is missing and nothing else, and the world then simulates it with
 * MuJoCo's own collision and joint damping (src/cassie/step.c,
 * domain.c). Mapping by names after a plain load could not add geoms or
 * sites; editing the text can, and keeps every figure of the model as
 * written.
 * Private to src/cassie/. */
#ifndef CASSIE_FOREIGN_H
#define CASSIE_FOREIGN_H

#include <stddef.h>

#include <mujoco/mujoco.h>

/* The controller's foot point in the foot body's frame (the middle of the
 * sole capsule; models/cassie.xml's sites "left-foot"/"right-foot"). */
#define CAS_FOOT_SITE_POS "0.00846 0.0412 0"

/* Nonzero when `m` is mcplan's own kind of model (predefined pairs, a
 * geom "floor", the box pool from "barrier0", soles "left-sole" and
 * "right-sole", sites "left-foot" and "right-foot"). */
int cas_model_is_native(const mjModel *m);

/* Load `path`: a native model as MuJoCo compiles it; any other with, where
 * it lacks them, a floor plane ("floor"), a pool of CAS_MAX_BARRIERS box
 * geoms on a static body of their own (last in the tree) and the foot
 * sites. *foreign is set, and `note` says what was added ("" for a native
 * model). Includes (<include file=...>) are inlined first, so a scene
 * file works as well as a robot file. NULL with a reason in `why`. */
mjModel *cas_model_load(const char *path, int *foreign, char *note, size_t nn,
                        char *why, size_t n);

#endif
