<!--
  Electromagnetic vibratory feeder, 50 Hz, two-mass resonant system (seed 000 Part II
  section 14, Part III sections 1-3): the machine, included by scenes/em_feeder_50hz.xml
  (unloaded) and scenes/em_feeder_50hz_loaded.xml (with its bulk load).

  Design numbers (a small bench feeder; where each comes from):
    trough (working member + armature)  m1 = 15 kg     800 x 200 mm steel trough with bracket
    reactive mass (housing + stator)    m2 = 35 kg     m2/m1 ~ 2.3, usual for such feeders
    reduced mass   mu = m1 m2 / (m1 + m2) = 10.5 kg
    line of force: the exciter axis at beta = 20 deg to the horizontal passes through the
      trough's centre of mass with its design load (2.1 kg bed 17 mm deep: 20.4 mm below the
      trough's origin) and through the reactive mass's centre of mass, 140 mm lower and
      385 mm behind ("in the best case the direction of the exciting force corresponds to the
      direction of the axis of the spring and passes through the center of gravity", seed 000
      Part I §1.4): the resultant of the four main springs (two pairs 30 mm either side of the
      line) and the magnet's pull both act along it, so the working mode is a translation
      along the axis with no pitching (vibro modes: 52.0 Hz, trough 70 %)
    main springs: 4 coil springs along the exciter axis, 280 kN/m each, k = 1.12 MN/m;
      sqrt(k / mu) / (2 pi) = 52.0 Hz, 4 % above the 50 Hz supply (sub-resonant tuning: the
      load's added mass lowers f0 towards, not through, 50 Hz, and the amplitude falls as the
      bed grows, 0.80 -> 0.75 mm for the 2.1 kg bed);
      transverse / normal stiffness 450 / 670 kN/m and bending stiffness about the trough's
      x / y / z axes 4000 / 36000 / 18000 N m/rad as joint springs, chosen so that no
      parasitic mode sits near 25, 50 or 100 Hz (they fall at 30-40 Hz and 72-79 Hz)
    damping of the main springs: 54 N s/m per spring -> zeta 0.034 in the working mode
    suspension: rubber mounts at the machine's centre of mass (its weight puts no moment on
      them), 2.2-5 Hz in all six directions, zeta about 0.1 (vertical 31.6 kN/m for 50 kg at
      4 Hz; pre-loaded by springref so qpos0 is at rest)
    trough tilt 0
    electromagnet: U-core, 2 pole faces of 12 cm^2, air gap 2.5 mm, iron path 0.25 m at
      mu_r 2500, 4000 turns, 180 ohm (about 1 km of 0.35 mm copper wire), half-wave diode
      on 230 V / 50 Hz: peak flux ~ 2 sqrt(2) U / (W omega) = 0.5 mWb less the resistive
      drop (0.35 T), peak force ~ 130 N -> double amplitude ~ 1.1 mm, throw number ~ 1.4.
-->
<mujoco model="em_feeder_50hz">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0001" integrator="implicitfast" gravity="0 0 -9.81"/>
  <include file="../mjcf/feeder_defaults.xml"/>

  <custom>
    <text name="vibro.magnet.plugin" data="electromagnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="230"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.phase_deg" data="0"/>
    <numeric name="vibro.magnet.turns" data="4000"/>
    <numeric name="vibro.magnet.resistance_ohm" data="180"/>
    <numeric name="vibro.magnet.gap_m" data="0.0025"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.0012"/>
    <numeric name="vibro.magnet.poles" data="2"/>
    <numeric name="vibro.magnet.iron_path_m" data="0.25"/>
    <numeric name="vibro.magnet.iron_permeability" data="2500"/>
  </custom>

  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1"/>
    <geom name="floor" type="plane" size="1 1 0.01" material="ground" class="machine"/>

    <!-- Reactive mass: exciter housing with the stator, on rubber mounts. -->
    <body name="reactive_mass" pos="-0.26925 0 0.3416">
      <inertial pos="-0.11539 0 -0.042" mass="35" diaginertia="0.124 1.079 1.145"/>
      <joint name="mount_x" type="slide" axis="1 0 0" stiffness="17765" damping="180"/>
      <joint name="mount_y" type="slide" axis="0 1 0" stiffness="17765" damping="180"/>
      <joint name="mount_z" type="slide" axis="0 0 1" stiffness="31583" damping="250" springref="0.015531"/>
      <joint name="mount_rx" type="hinge" axis="1 0 0" stiffness="300" damping="3"/>
      <joint name="mount_ry" type="hinge" axis="0 1 0" stiffness="1100" damping="13"/>
      <joint name="mount_rz" type="hinge" axis="0 0 1" stiffness="700" damping="10"/>
      <geom name="housing" class="machine" type="box" size="0.30 0.09 0.05" pos="-0.11539 0 -0.042" material="paint"/>
      <site name="spring1_base" class="machine" pos="0.11925 0.07 0.01148"/>
      <site name="spring2_base" class="machine" pos="0.11925 -0.07 0.01148"/>
      <site name="spring3_base" class="machine" pos="-0.03075 0.07 0.02073"/>
      <site name="spring4_base" class="machine" pos="-0.03075 -0.07 0.02073"/>

      <!-- Stator: fixed to the housing, z axis along the exciter axis (70 deg about y
           turns z onto (cos 20, 0, sin 20)). Its site is the pole face; vibro moves this
           body so that the gap at qpos0 equals vibro.magnet.gap_m. -->
      <body name="stator" pos="0.078427 0 0.028545" euler="0 70 0">
        <site name="stator" class="machine" size="0.006"/>
        <geom name="stator_pole" class="stop" type="box" size="0.03 0.06 0.02" pos="0 0 -0.02"/>
        <geom name="coil" class="machine" type="cylinder" size="0.035 0.012" pos="0 0 -0.025" material="copper"/>
      </body>

      <!-- Trough: the working member, on the main springs. Joints measured from its
           centre of mass: along/transverse/normal to the exciter axis and three rotations. -->
      <body name="trough" pos="0.26925 0 0.1184">
        <inertial pos="0 0 -0.02" mass="15" diaginertia="0.070 0.83 0.86"/>
        <joint name="spring_axial" type="slide" axis="0.939693 0 0.342020"/>
        <joint name="spring_transverse" type="slide" axis="0 1 0" stiffness="450000" damping="150"/>
        <joint name="spring_normal" type="slide" axis="-0.342020 0 0.939693" stiffness="670000" damping="150"/>
        <joint name="spring_rx" type="hinge" axis="1 0 0" stiffness="4000" damping="3"/>
        <joint name="spring_ry" type="hinge" axis="0 1 0" stiffness="36000" damping="6"/>
        <joint name="spring_rz" type="hinge" axis="0 0 1" stiffness="18000" damping="6"/>
        <include file="../mjcf/trough_800x200.xml"/>
        <geom name="bracket" class="machine" type="box" size="0.02 0.05 0.025" pos="-0.17883 0 -0.06785" material="steel"/>
        <site name="armature" class="machine" size="0.006" pos="-0.188477 0 -0.089" euler="0 70 0"/>
        <geom name="armature_plate" class="stop" type="box" size="0.03 0.06 0.006" pos="-0.182839 0 -0.086948" euler="0 70 0"/>
        <site name="trough_accelerometer" class="machine" size="0.005"/>
        <site name="spring1_top" class="machine" pos="-0.07482 0.07 -0.07956"/>
        <site name="spring2_top" class="machine" pos="-0.07482 -0.07 -0.07956"/>
        <site name="spring3_top" class="machine" pos="-0.22482 0.07 -0.0703"/>
        <site name="spring4_top" class="machine" pos="-0.22482 -0.07 -0.0703"/>
      </body>
    </body>
  </worldbody>

  <!-- Main springs: each acts along its current direction between its attachment
       points (large-displacement law, seed 000 eq. I.12-I.19); rest length = qpos0. -->
  <tendon>
    <spatial name="spring1" class="spring" stiffness="280000" damping="54"><site site="spring1_base"/><site site="spring1_top"/></spatial>
    <spatial name="spring2" class="spring" stiffness="280000" damping="54"><site site="spring2_base"/><site site="spring2_top"/></spatial>
    <spatial name="spring3" class="spring" stiffness="280000" damping="54"><site site="spring3_base"/><site site="spring3_top"/></spatial>
    <spatial name="spring4" class="spring" stiffness="280000" damping="54"><site site="spring4_base"/><site site="spring4_top"/></spatial>
  </tendon>

  <!-- Mechanical stop: the armature hits the stator pole when the gap closes. -->
  <contact>
    <pair name="armature_stop" geom1="armature_plate" geom2="stator_pole" condim="1" solref="0.0005 1"/>
  </contact>

  <!-- The electromagnet's force, written each step by vibro (ctrl = -attraction). -->
  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>

  <sensor>
    <actuatorfrc name="magnet_force" actuator="magnet"/>
    <actuatorpos name="magnet_gap" actuator="magnet"/>
    <!-- the trough's acceleration at its origin, for a controller (em_feeder_controlled.xml) -->
    <accelerometer name="trough_accelerometer" site="trough_accelerometer"/>
  </sensor>
</mujoco>
