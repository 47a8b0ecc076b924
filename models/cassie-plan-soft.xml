<!--
  Cassie for mcplan's planners, the soft one: a cheaper copy of
  models/cassie.xml that keeps the shin and heel springs (same joints, same
  names, same 35 qpos / 32 qvel: the same portable state), for a planner
  whose world runs the full model (docs/cassie-weave.md, section 5).
  models/cassie-plan.xml makes the legs rigid and costs about 1 cm a
  cycle of prediction error; this one keeps their compliance.

  What differs from models/cassie.xml, and why:
  - Timestep 8.33 ms (0.3 s / 36, 36 steps a cycle) instead of 4 ms; the
    full model diverges at 6 ms. cas_world_set_rates takes up to a model
    file's own step (src/cassie/domain.c, w->dt_max).
  - armature 0.01 on each heel spring and 0.02 on each shin. The heel
    spring (1250 N m/rad on a 0.126 kg link) is the mode that diverges
    when it is integrated explicitly past 5 ms; the armature adds inertia
    to its deflection only (the spring at rest moves with the tarsus as
    before) and lowers its frequency below what an 8.33 ms step holds.
    The shin's keeps the sidesteps and turns upright at this step. Without
    the heel armature the model diverges at 6 ms and beyond; 0.003 holds
    at 6 ms, not at 7.5; 0.03 and more fall at 6-7.5 ms (the heel lags).
  - Equality impedance solimp="0.955 0.975 0.001" instead of the default
    0.9 0.95. cas_world_set_rates floors the equalities' time constant at
    two steps (16.7 ms here, 8 ms in the full model at 4 ms), which makes
    the achilles rod's connect four times as compliant under the leg's
    load (the static violation goes with (1-d)/d times the time constant
    squared): at the full model's impedance that alone costs 2.2 cm of
    pelvis height a cycle. The raised impedance gives back about the
    full model's static compliance at the longer time constant.
  - The plantar chain as one-row joint couplings on the rigid chain's curve
    (foot-crank(foot), plantar-rod(foot), as in models/cassie-plan.xml);
    the achilles chain stays closed by its connect (a tarsus coupled to
    the knee, even as a fixed tendon of tarsus + 1.36 shin + 0.80 heel,
    diverges at 6 ms and beyond).
  Measured (make callgrind-cassie, make cassie-plan-error,
  build/mcplan-cassie-walk accuracy 30 models/cassie-plan-soft.xml):
    instructions per simulated second of walking 4.41e7 (the full model
    8.89e7, models/cassie-plan.xml 4.42e7);
    the next 0.3 s cycle from 300 states of random walking on the full
    model, against the full model: pelvis position mean 2.7 mm (95th
    percentile 5.8 mm), height 6.1 mm, yaw 0.007 rad, velocity 0.020 m/s
    (p95 0.040); models/cassie-plan.xml: 7.0 / 12.6 mm, 11.5 mm, 0.008
    rad, 0.047 / 0.076 m/s. No fall predicted that did not happen or back.
    Every action held 30 s within 2.1 % of its target, a random action
    each cycle upright on 20/20 seeds.
    Over the next 15 cycles (a 4.5 s plan) it strays 22 mm sideways (the
    rigid model 32 mm) but runs 11 cm ahead of the world (the rigid one
    8 cm behind). Planning on it, the world on the full model, on the
    weave course (MCDS, 4.5 s, 30 s budget, 100 paired trials, base seed
    2027): 71/100 against the full model's 84/100 (discordant 25 / 12,
    exact McNemar p = 0.047) and models/cassie-plan.xml's 50/100.
    A narrow window: shin armature 0.015, or an impedance of 0.95 0.97
    or 0.96 0.978, lets an action fall at this step.
  The rest of the file is models/cassie.xml as it is, including its notes:
-->
<!--
  Cassie for mcplan: the project's own MJCF, written from Agility Robotics'
  published Cassie description (MuJoCo Menagerie, agility_cassie).

  The masses, inertias, joint frames, axes and ranges, spring stiffnesses,
  closed-chain anchors, gears and control ranges are the manufacturer's
  figures, and are covered by their licence:

    Copyright (c) 2022 Agility Robotics
    MIT licence; the full text is in models/LICENSE.cassie.

  What differs from the reference, and why:
  - No meshes, and no purely visual geoms. Every geom is a primitive
    (capsule, box, sphere) that collides with something: the soles with
    the floor, the pelvis, thigh, shin and tarsus with the barriers. The
    reference meshes were visual only (contype 0) and every body has its
    own inertial, so the dynamics are the same. The rods, springs, cranks
    and hip links once had contype-0 capsules too; MuJoCo still posed and
    bounded them every step (7 % of it), so they are gone.
  - Timestep 4 ms instead of 0.5 ms (the reference notes larger values stay
    stable); the walking controller runs on every step (250 Hz). The
    equality and contact time constants below stay the model's 5 ms;
    cas_world_set_rates floors them at two steps, so at 4 ms they act as
    8 ms (MuJoCo's refsafe would do the same). cas_world_set_rates goes
    back to finer steps (the tests walk at 0.5, 1 and 2 ms as well).
    Instructions in cas_advance per simulated second of walking, counted
    by callgrind (build/mcplan-cassie-walk walk 6, collecting in cas_advance only):
    the former 2 ms default 2.34e8; now 2 ms 2.03e8, 3 ms 1.36e8,
    4 ms 1.03e8 (2.27x fewer than before). CPU-time real-time factor on
    one thread (the Cassie figures of build/mcplan-bench, old and new side
    by side on this loaded 2-core machine): 47-50x before, 101-112x now;
    an MCDS
    cycle at the 30 s budget on 2 threads, 560-655 ms before, 300-330 ms
    now. (An older controller made only 0.68 of `faster`'s 0.9 m/s at
    4 ms; the current one, with its velocity integrals, makes 0.905.)
    Accuracy at 4 ms (build/mcplan-cassie-walk accuracy: each action held 60 s,
    mean over 20-60 s against its target): walk +0.7 %, faster +0.6 %,
    slower +1.1 %, side-left/right sideways speed -0.4/-0.3 %, turns'
    yaw rate +0.1/-0.1 %; a random action every 0.3 s for 60 s stays
    upright on 20/20 seeds (the sideways velocity integral, ki_place_y in
    src/cassie/control.c, removes a 3 % sideways shortfall the sidesteps
    had at 4 ms, and -1.8/-2.3 % at 2 ms). Against the same controller on a 0.5 ms step
    (build/mcplan-cassie-walk physics 30, CAS_DT=0.0005): mean speed over 10-30 s
    0.6037 vs 0.6037 m/s, step length 0.1956 vs 0.1944 m (+0.6 %), step
    period 0.324 vs 0.322 s, pelvis height 0.973 vs 0.967 m with a
    3.6 vs 2.3 mm spread: the stiff shin and heel springs are integrated
    explicitly, and 4 ms is coarse for them. Over a 10 s walk (3.3-10 s,
    the velocity integrals still settling) the speed is 0.640 vs 0.614
    m/s. 5 ms and above are refused by cas_world_set_rates.
  - Joint damping (the hips, knees, feet, foot cranks, shins, tarsi and
    achilles rods) is read from this file but applied by cas_advance, not
    by MuJoCo: with any damping MuJoCo's Euler step factorizes M + h D a
    second time every step (6 % of it). cas_advance applies each dof's
    damping implicitly on its own (b / (1 + h b / M_ii)), which keeps the
    light achilles rods' spin stable at 4 ms; at 1 ms a 6 s walk matches
    MuJoCo's own damping within 2 % (tests/test_cassie_walk.c).
  - Only the feet collide with the floor (contype 1 / conaffinity 1).
    Pelvis, thigh and shin geoms only collide with the boxes (contype 2 /
    conaffinity 2); robot self-collision is off. Collision is
    "predefined": MuJoCo 2.2's all-pairs collision tests every robot
    body against every world geom each step (10 % of a step with the 12
    parked barriers, and it grows with every box). The <contact> pairs are
    the two soles on the floor and 64 slots that src/cassie/step.c fills
    every step with the robot geoms whose bounding spheres reach a placed
    box (tested against the oriented box), so the contacts are the ones
    all-pairs collision would find.
  - condim 3 on the foot/floor pair (the reference used condim 1 in its
    defaults with a condim-3 floor; MuJoCo takes the larger).
  - Solver: Newton, 20 iterations, tolerance 1e-8. It converges in 1.2
    iterations a step on average; the cost is the first dense Hessian
    (J'DJ + M, 32 dofs, and its Cholesky: a quarter of a step). Measured
    and not taken (callgrind, build/mcplan-cassie-walk walk 6, with the explicit
    pairs): Newton with 1 iteration falls; 2 iterations count the same;
    jacobian="sparse" 1.15e8 per simulated s (more, not less); PGS with
    3 iterations and a projection J M^-1 J' of our own over each row's
    dof support 7.3e7, but it is not converged: a fall overshoots the
    tilt limit by more than 0.1 rad in one step and a 1 ms walk differs
    9 % between applied and MuJoCo damping (tests/test_cassie_domain.c,
    tests/test_cassie_walk.c fail); PGS 8 iterations 8.4e7 still fails
    the first; CG with 5 iterations falls.
  - A pool of 64 box geoms ("barrier0".."barrier63") on a static body of
    their own ("boxes", last in the tree, massless), parked far away;
    src/cassie/course.c and field.c place a list of boxes (x, y, yaw,
    half sizes) into them at init. Being the tail of the geom list, they
    are posed once per state restore rather than in every step's
    kinematics (64 world geoms cost 3 % of a step there).
    Instructions per simulated second of walking (make callgrind-cassie):
    1.03e8 before these three changes, 8.89e7 after (flat; 8.95e7 in the
    first 3 s on a field, boxes near).
  - Sites at the middle of each foot (the controller's foot point).
-->
<mujoco model="cassie-mcplan-plan-soft">
  <compiler eulerseq="zyx" angle="degree" autolimits="true"/>

  <option timestep="0.00833333333333333" solver="Newton" iterations="20" tolerance="1e-8" collision="predefined"/>

  <size nkey="1"/>

  <default>
    <geom contype="0" conaffinity="0" condim="1" solref="0.005 1" group="1"
          rgba="0.55 0.55 0.6 1"/>
    <!-- the planning model: impedance raised (section 5 of docs/cassie-weave.md) -->
    <equality solref="0.005 1" solimp="0.955 0.975 0.001"/>
    <!-- actuated hip roll/yaw joints -->
    <default class="hip-ry">
      <joint type="hinge" damping="1" armature="0.038125"/>
    </default>
    <!-- actuated hip pitch and knee joints -->
    <default class="hip-pk">
      <joint type="hinge" damping="1" armature="0.09344"/>
    </default>
    <!-- geoms that only the barriers see -->
    <default class="body">
      <geom type="capsule" contype="2" conaffinity="0" rgba="0.25 0.3 0.4 1"/>
    </default>
    <!-- feet: floor and barriers -->
    <default class="sole">
      <geom type="capsule" contype="3" conaffinity="0" condim="3" friction="1 0.005 0.0001"
            rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="barrier">
      <geom type="box" contype="0" conaffinity="2" condim="3" size="0.1 0.6 0.5"
            rgba="0.8 0.3 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <light name="top" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.125" contype="0" conaffinity="1" condim="3"
          rgba="0.3 0.4 0.5 1"/>


    <body name="pelvis" pos="0 0 1.1">
      <freejoint name="root"/>
      <inertial pos="0.05066 0.000346 0.02841" mass="10.33"
                fullinertia="0.085821 0.049222 0.08626 1.276e-05 -0.00016022 -0.000414"/>
      <geom name="pelvis" class="body" type="box" size="0.1 0.12 0.09" pos="0.03 0 0.03"/>
      <geom class="body" size="0.06" fromto="-0.04 0.14 0.01 0.02 0.14 0.01"/>
      <geom class="body" size="0.06" fromto="-0.04 -0.14 0.01 0.02 -0.14 0.01"/>
      <site name="imu" size="0.01" pos="0.03155 0 -0.07996"/>

      <!-- ================= left leg ================= -->
      <body name="left-hip-roll" pos="0.021 0.135 0" xyaxes="0 0 -1 0 1 0">
        <inertial pos="-0.01793 0.0001 -0.04428" mass="1.82"
                  fullinertia="0.003431 0.003793 0.002135 -6.65e-07 -0.00084 3.99e-06"/>
        <joint name="left-hip-roll" class="hip-ry" range="-15 22.5"/>
        <body name="left-hip-yaw" pos="0 0 -0.07" xyaxes="0 0 1 0 1 0">
          <inertial pos="0 -1e-05 -0.034277" mass="1.171"
                    fullinertia="0.002443 0.002803 0.000842 -4e-08 2.462e-07 -2.71e-08"/>
          <joint name="left-hip-yaw" class="hip-ry" range="-22.5 22.5"/>
          <body name="left-hip-pitch" pos="0 0 -0.09" xyaxes="0 0 -1 1 0 0">
            <inertial pos="0.05946 5e-05 -0.03581" mass="5.52"
                      fullinertia="0.010898 0.029714 0.030257 -0.0002669 -5.721e-05 9.17e-06"/>
            <joint name="left-hip-pitch" class="hip-pk" range="-50 80"/>
            <geom class="body" size="0.06" fromto="0 0 -0.05 0.12 0 -0.05"/>
            <body name="left-achilles-rod" pos="0 0 0.045"
                  xyaxes="0.7922 -0.60599 -0.072096 0.60349 0.79547 -0.054922">
              <inertial pos="0.24719 0 0" mass="0.1567"
                        fullinertia="3.754e-06 0.004487 0.004488 -3.74e-08 -1.61e-08 0"/>
              <joint name="left-achilles-rod" type="ball" damping="0.01"/>
            </body>
            <body name="left-knee" pos="0.12 0 0.0045" xyaxes="0.70711 -0.70711 0 0.70711 0.70711 0">
              <inertial pos="0.023 0.03207 -0.002181" mass="0.7578"
                        fullinertia="0.001376 0.0010335 0.0021637 -0.00039744 -4.085e-05 -5.374e-05"/>
              <joint name="left-knee" class="hip-pk" ref="-45" range="-164 -37"/>
              <body name="left-knee-spring" pos="0.06068 0.08241 0">
                <inertial pos="0.0836 0.0034 0" mass="0.186"
                          fullinertia="5.215e-05 0.00041205 0.0003669 6.87e-06 0 0"/>
              </body>
              <body name="left-shin" pos="0.06068 0.04741 0">
                <inertial pos="0.18338 0.001169 0.0002123" mass="0.577"
                          fullinertia="0.00035939 0.014728 0.014707 -0.00020981 2.266e-05 -1.2e-07"/>
                <joint name="left-shin" type="hinge" range="-20 20" stiffness="1500" damping="0.1" armature="0.02"/>
                <geom class="body" size="0.03" fromto="-0.045 0.02 0 0.43476 0.02 0"/>
                <body name="left-tarsus" pos="0.43476 0.02 0" xyaxes="0.52992 0.84805 0 -0.84805 0.52992 0">
                  <inertial pos="0.11046 -0.03058 -0.00131" mass="0.782"
                            fullinertia="0.00039238 0.013595 0.013674 0.00023651 -4.987e-05 -4.82e-06"/>
                  <joint name="left-tarsus" type="hinge" ref="58" range="50 170" damping="0.1"/>
                  <geom class="body" size="0.025" fromto="0.01 -0.03 0 0.43 -0.04 0"/>
                  <body name="left-heel-spring" pos="-0.01269 -0.03059 0.00092"
                        xyaxes="-0.91211 0.40829 0.036948 -0.40992 -0.90952 -0.068841">
                    <inertial pos="0.081 0.0022 0" mass="0.126"
                              fullinertia="2.959e-05 0.00022231 0.0002007 7.15e-06 -6e-07 1e-07"/>
                    <joint name="left-heel-spring" type="hinge" stiffness="1250" armature="0.01"/>
                  </body>
                  <body name="left-foot-crank" pos="0.058 -0.034 0.02275">
                    <inertial pos="0.00493 2e-05 -0.00215" mass="0.1261"
                              fullinertia="2.6941e-05 4.9621e-05 6.3362e-05 -2.1e-09 -3.9623e-06 -1.09e-08"/>
                    <joint name="left-foot-crank" type="hinge" range="-140 -30" damping="1"/>
                    <body name="left-plantar-rod" pos="0.055 0 -0.00791">
                      <inertial pos="0.17792 0 0" mass="0.1186"
                                fullinertia="2.779e-06 0.001774 0.001775 -2.34e-08 -8.1e-09 0"/>
                      <joint name="left-plantar-rod" type="hinge"/>
                    </body>
                  </body>
                  <body name="left-foot" pos="0.408 -0.04 0">
                    <inertial pos="0.00474 0.02748 -0.00014" mass="0.1498"
                              fullinertia="0.00017388 0.00016793 0.00033261 0.00011814 1.36e-06 -4e-07"/>
                    <joint name="left-foot" type="hinge" range="-140 -30" damping="1" armature="0.01225"/>
                    <geom name="left-sole" class="sole" size="0.02"
                          fromto="-0.052821 0.092622 0 0.069746 -0.010224 0"/>
                    <site name="left-foot" size="0.01" pos="0.00846 0.0412 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ================= right leg (mirror of the left) ================= -->
      <body name="right-hip-roll" pos="0.021 -0.135 0" xyaxes="0 0 -1 0 1 0">
        <inertial pos="-0.01793 0.0001 -0.04428" mass="1.82"
                  fullinertia="0.003431 0.003793 0.002135 6.65e-07 -0.00084 -3.99e-06"/>
        <joint name="right-hip-roll" class="hip-ry" range="-22.5 15"/>
        <body name="right-hip-yaw" pos="0 0 -0.07" xyaxes="0 0 1 0 1 0">
          <inertial pos="0 1e-05 -0.034277" mass="1.171"
                    fullinertia="0.002443 0.002803 0.000842 4e-08 2.462e-07 2.71e-08"/>
          <joint name="right-hip-yaw" class="hip-ry" range="-22.5 22.5"/>
          <body name="right-hip-pitch" pos="0 0 -0.09" xyaxes="0 0 -1 1 0 0">
            <inertial pos="0.05946 5e-05 0.03581" mass="5.52"
                      fullinertia="0.010898 0.029714 0.030257 -0.0002669 5.721e-05 -9.17e-06"/>
            <joint name="right-hip-pitch" class="hip-pk" range="-50 80"/>
            <geom class="body" size="0.06" fromto="0 0 0.05 0.12 0 0.05"/>
            <body name="right-achilles-rod" pos="0 0 -0.045"
                  xyaxes="0.7922 -0.60599 0.072096 0.60349 0.79547 0.054922">
              <inertial pos="0.24719 0 0" mass="0.1567"
                        fullinertia="3.754e-06 0.004487 0.004488 -3.74e-08 1.61e-08 0"/>
              <joint name="right-achilles-rod" type="ball" damping="0.01"/>
            </body>
            <body name="right-knee" pos="0.12 0 -0.0045" xyaxes="0.70711 -0.70711 0 0.70711 0.70711 0">
              <inertial pos="0.023 0.03207 0.002181" mass="0.7578"
                        fullinertia="0.001376 0.0010335 0.0021637 -0.00039744 4.085e-05 5.374e-05"/>
              <joint name="right-knee" class="hip-pk" ref="-45" range="-164 -37"/>
              <body name="right-knee-spring" pos="0.06068 0.08241 0">
                <inertial pos="0.0836 0.0034 0" mass="0.186"
                          fullinertia="5.215e-05 0.00041205 0.0003669 6.87e-06 0 0"/>
              </body>
              <body name="right-shin" pos="0.06068 0.04741 0">
                <inertial pos="0.18338 0.001169 -0.0002123" mass="0.577"
                          fullinertia="0.00035939 0.014728 0.014707 -0.00020981 -2.266e-05 1.2e-07"/>
                <joint name="right-shin" type="hinge" range="-20 20" stiffness="1500" damping="0.1" armature="0.02"/>
                <geom class="body" size="0.03" fromto="-0.045 0.02 0 0.43476 0.02 0"/>
                <body name="right-tarsus" pos="0.43476 0.02 0" xyaxes="0.52992 0.84805 0 -0.84805 0.52992 0">
                  <inertial pos="0.11046 -0.03058 0.00131" mass="0.782"
                            fullinertia="0.00039238 0.013595 0.013674 0.00023651 4.987e-05 4.82e-06"/>
                  <joint name="right-tarsus" type="hinge" ref="58" range="50 170" damping="0.1"/>
                  <geom class="body" size="0.025" fromto="0.01 -0.03 0 0.43 -0.04 0"/>
                  <body name="right-heel-spring" pos="-0.01269 -0.03059 -0.00092"
                        xyaxes="-0.91211 0.40829 -0.036948 -0.40992 -0.90952 0.068841">
                    <inertial pos="0.081 0.0022 0" mass="0.126"
                              fullinertia="2.959e-05 0.00022231 0.0002007 7.15e-06 6e-07 -1e-07"/>
                    <joint name="right-heel-spring" type="hinge" stiffness="1250" armature="0.01"/>
                  </body>
                  <body name="right-foot-crank" pos="0.058 -0.034 -0.02275">
                    <inertial pos="0.00493 2e-05 0.00215" mass="0.1261"
                              fullinertia="2.6941e-05 4.9621e-05 6.3362e-05 -2.1e-09 3.9623e-06 1.09e-08"/>
                    <joint name="right-foot-crank" type="hinge" range="-140 -30" damping="1"/>
                    <body name="right-plantar-rod" pos="0.055 0 0.00791">
                      <inertial pos="0.17792 0 0" mass="0.1186"
                                fullinertia="2.779e-06 0.001774 0.001775 -2.34e-08 8.1e-09 0"/>
                      <joint name="right-plantar-rod" type="hinge"/>
                    </body>
                  </body>
                  <body name="right-foot" pos="0.408 -0.04 0">
                    <inertial pos="0.00474 0.02748 0.00014" mass="0.1498"
                              fullinertia="0.00017388 0.00016793 0.00033261 0.00011814 -1.36e-06 4e-07"/>
                    <joint name="right-foot" type="hinge" range="-140 -30" damping="1" armature="0.01225"/>
                    <geom name="right-sole" class="sole" size="0.02"
                          fromto="-0.052821 0.092622 0 0.069746 -0.010224 0"/>
                    <site name="right-foot" size="0.01" pos="0.00846 0.0412 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- box pool, parked off-course (placed by the course or field
         generator). A static body of its own, last, so that its geoms are
         the tail of the geom list: src/cassie/step.c poses them once
         instead of every step. -->
    <body name="boxes">
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <geom name="barrier0"  class="barrier" pos="0 100 -5"/>
      <geom name="barrier1"  class="barrier" pos="0 101 -5"/>
      <geom name="barrier2"  class="barrier" pos="0 102 -5"/>
      <geom name="barrier3"  class="barrier" pos="0 103 -5"/>
      <geom name="barrier4"  class="barrier" pos="0 104 -5"/>
      <geom name="barrier5"  class="barrier" pos="0 105 -5"/>
      <geom name="barrier6"  class="barrier" pos="0 106 -5"/>
      <geom name="barrier7"  class="barrier" pos="0 107 -5"/>
      <geom name="barrier8"  class="barrier" pos="0 108 -5"/>
      <geom name="barrier9"  class="barrier" pos="0 109 -5"/>
      <geom name="barrier10" class="barrier" pos="0 110 -5"/>
      <geom name="barrier11" class="barrier" pos="0 111 -5"/>
      <geom name="barrier12" class="barrier" pos="0 112 -5"/>
      <geom name="barrier13" class="barrier" pos="0 113 -5"/>
      <geom name="barrier14" class="barrier" pos="0 114 -5"/>
      <geom name="barrier15" class="barrier" pos="0 115 -5"/>
      <geom name="barrier16" class="barrier" pos="0 116 -5"/>
      <geom name="barrier17" class="barrier" pos="0 117 -5"/>
      <geom name="barrier18" class="barrier" pos="0 118 -5"/>
      <geom name="barrier19" class="barrier" pos="0 119 -5"/>
      <geom name="barrier20" class="barrier" pos="0 120 -5"/>
      <geom name="barrier21" class="barrier" pos="0 121 -5"/>
      <geom name="barrier22" class="barrier" pos="0 122 -5"/>
      <geom name="barrier23" class="barrier" pos="0 123 -5"/>
      <geom name="barrier24" class="barrier" pos="0 124 -5"/>
      <geom name="barrier25" class="barrier" pos="0 125 -5"/>
      <geom name="barrier26" class="barrier" pos="0 126 -5"/>
      <geom name="barrier27" class="barrier" pos="0 127 -5"/>
      <geom name="barrier28" class="barrier" pos="0 128 -5"/>
      <geom name="barrier29" class="barrier" pos="0 129 -5"/>
      <geom name="barrier30" class="barrier" pos="0 130 -5"/>
      <geom name="barrier31" class="barrier" pos="0 131 -5"/>
      <geom name="barrier32" class="barrier" pos="0 132 -5"/>
      <geom name="barrier33" class="barrier" pos="0 133 -5"/>
      <geom name="barrier34" class="barrier" pos="0 134 -5"/>
      <geom name="barrier35" class="barrier" pos="0 135 -5"/>
      <geom name="barrier36" class="barrier" pos="0 136 -5"/>
      <geom name="barrier37" class="barrier" pos="0 137 -5"/>
      <geom name="barrier38" class="barrier" pos="0 138 -5"/>
      <geom name="barrier39" class="barrier" pos="0 139 -5"/>
      <geom name="barrier40" class="barrier" pos="0 140 -5"/>
      <geom name="barrier41" class="barrier" pos="0 141 -5"/>
      <geom name="barrier42" class="barrier" pos="0 142 -5"/>
      <geom name="barrier43" class="barrier" pos="0 143 -5"/>
      <geom name="barrier44" class="barrier" pos="0 144 -5"/>
      <geom name="barrier45" class="barrier" pos="0 145 -5"/>
      <geom name="barrier46" class="barrier" pos="0 146 -5"/>
      <geom name="barrier47" class="barrier" pos="0 147 -5"/>
      <geom name="barrier48" class="barrier" pos="0 148 -5"/>
      <geom name="barrier49" class="barrier" pos="0 149 -5"/>
      <geom name="barrier50" class="barrier" pos="0 150 -5"/>
      <geom name="barrier51" class="barrier" pos="0 151 -5"/>
      <geom name="barrier52" class="barrier" pos="0 152 -5"/>
      <geom name="barrier53" class="barrier" pos="0 153 -5"/>
      <geom name="barrier54" class="barrier" pos="0 154 -5"/>
      <geom name="barrier55" class="barrier" pos="0 155 -5"/>
      <geom name="barrier56" class="barrier" pos="0 156 -5"/>
      <geom name="barrier57" class="barrier" pos="0 157 -5"/>
      <geom name="barrier58" class="barrier" pos="0 158 -5"/>
      <geom name="barrier59" class="barrier" pos="0 159 -5"/>
      <geom name="barrier60" class="barrier" pos="0 160 -5"/>
      <geom name="barrier61" class="barrier" pos="0 161 -5"/>
      <geom name="barrier62" class="barrier" pos="0 162 -5"/>
      <geom name="barrier63" class="barrier" pos="0 163 -5"/>
    </body>
  </worldbody>

  <!-- Collision pairs (collision="predefined"): the soles on the floor, then
       slots that src/cassie/step.c fills every step with the robot geoms
       whose bounding spheres reach a placed box (MuJoCo 2.2 would otherwise
       test every robot geom against every world geom each step). -->
  <contact>
    <pair geom1="left-sole" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="right-sole" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
    <pair geom1="pelvis" geom2="barrier0" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.005 1"/>
  </contact>

  <!-- The soft planning model's chains: the achilles rods close onto the
       heel springs as in the full model (a connect, 3 rows each); the
       plantar chain is one-row joint couplings on the rigid chain's curve
       (foot-crank(foot), plantar-rod(foot), as models/cassie-plan.xml). -->
  <equality>
    <connect name="left-achilles"   body1="left-achilles-rod"  body2="left-heel-spring"  anchor="0.5012 0 0"/>
    <joint name="left-crank-foot" joint1="left-foot-crank" joint2="left-foot" polycoef="0.132539 1.0297 0.013366 0.002751 0"/>
    <joint name="left-plantar-foot" joint1="left-plantar-rod" joint2="left-foot" polycoef="-0.152695 -1.03209 -0.014248 -0.002797 0"/>
    <connect name="right-achilles"  body1="right-achilles-rod" body2="right-heel-spring" anchor="0.5012 0 0"/>
    <joint name="right-crank-foot" joint1="right-foot-crank" joint2="right-foot" polycoef="0.132539 1.0297 0.013366 0.002751 0"/>
    <joint name="right-plantar-foot" joint1="right-plantar-rod" joint2="right-foot" polycoef="-0.152695 -1.03209 -0.014248 -0.002797 0"/>
  </equality>

  <!-- ctrl is motor torque (N m); gear is the transmission ratio -->
  <actuator>
    <motor name="left-hip-roll"   joint="left-hip-roll"   gear="25" ctrlrange="-4.5 4.5"/>
    <motor name="left-hip-yaw"    joint="left-hip-yaw"    gear="25" ctrlrange="-4.5 4.5"/>
    <motor name="left-hip-pitch"  joint="left-hip-pitch"  gear="16" ctrlrange="-12.2 12.2"/>
    <motor name="left-knee"       joint="left-knee"       gear="16" ctrlrange="-12.2 12.2"/>
    <motor name="left-foot"       joint="left-foot"       gear="50" ctrlrange="-0.9 0.9"/>
    <motor name="right-hip-roll"  joint="right-hip-roll"  gear="25" ctrlrange="-4.5 4.5"/>
    <motor name="right-hip-yaw"   joint="right-hip-yaw"   gear="25" ctrlrange="-4.5 4.5"/>
    <motor name="right-hip-pitch" joint="right-hip-pitch" gear="16" ctrlrange="-12.2 12.2"/>
    <motor name="right-knee"      joint="right-knee"      gear="16" ctrlrange="-12.2 12.2"/>
    <motor name="right-foot"      joint="right-foot"      gear="50" ctrlrange="-0.9 0.9"/>
  </actuator>

  <!-- standing pose (the manufacturer's) -->
  <keyframe>
    <key name="home" qpos="0 0 1.0059301 1 0 0 0
        0.00449956 0 0.497301 0.97861 -0.0164104 0.0177766 -0.204298 -1.1997 0 1.42671
        -2.25907e-06 -1.52439 1.50645 -1.59681
        -0.00449956 0 0.497301 0.97874 0.0038687 -0.0151572 -0.204509 -1.1997 0 1.42671
        0 -1.52439 1.50645 -1.59681"/>
  </keyframe>
</mujoco>
