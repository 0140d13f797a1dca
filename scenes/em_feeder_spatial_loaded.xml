<!--
  The three-mass machine of seed 000 Part I §1.4 (Fig. I.5-I.6, eq. I.41-I.42): reactive mass,
  trough and the transported load, each free in all six directions, with the errors of the
  exciting force as scene parameters (plugin design_errors, all zero here) so that transport
  can be measured against them (Fig. I.12-I.20; python -m bench run design_error_transport):

    vibro run scenes/em_feeder_spatial_loaded.xml --set errors.phi0_rad=0.1

  Design numbers (a 50 Hz bench feeder built to transport; where each comes from):
    trough m1 = 15 kg (800 x 200 mm, as mjcf/em_feeder_50hz.xml), reactive mass m2 = 35 kg; both
      centres of mass lie on the line of the magnet's pull and the four main springs' resultant
      passes through the trough's centre of mass, so that without errors the trough translates
      along the exciter axis (the book's ideal machine, as mjcf/em_feeder_50hz.xml is too);
    vibration angle beta = 20 deg (exciter axis to horizontal), trough tilt 0;
    main springs 4 x 285.6 kN/m along the exciter axis: f0 = sqrt(k / mu) / (2 pi) = 52.5 Hz
      with mu = m1 m2 / (m1 + m2) = 10.5 kg (sub-resonant tuning: the load's mass lowers f0
      towards 50 Hz, not through it), damping 49 N s/m per spring;
    transverse / normal stiffness 450 / 670 kN/m and bending 6000 / 20000 / 15000 N m/rad
      about the trough's x / y / z as joint springs at its centre of mass: parasitic modes at
      25-45 Hz, none near 50 Hz (`vibro modes`); the bench tunes one of them to 50 Hz;
    reactive mass on rubber mounts, 2.5-4 Hz (pre-loaded by springref: qpos0 is at rest);
    electromagnet of em_feeder_50hz.xml (2 x 12 cm^2, 4000 turns, 180 ohm, gap 2.5 mm) on a
      half-wave diode at 290 V / 50 Hz: trough double amplitude about 1.1 mm along the axis,
      throw number Gamma = A w^2 sin(beta) / g about 1.9 with the load on it;
    load: one cube of 56 mm (0.45 kg, 2500 kg/m^3), mu = 0.5, e = 0.1 on the bottom, placed
      on the centre line 100-210 mm from the inlet (bulk_load, shape box, count 1): a rigid
      block is the book's transported load M3 (eq. I.42) and the body the material-point
      theory describes (vibro.references.point_theory), and one body gives a clean vertical trajectory
      z3 and a transport velocity resolvable in one second; time step 0.1 ms (1 ms contacts).
-->
<mujoco model="em_feeder_spatial_loaded">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0001" integrator="implicitfast" gravity="0 0 -9.81" cone="elliptic"/>
  <include file="../mjcf/feeder_defaults.xml"/>

  <custom>
    <text name="vibro.magnet.plugin" data="electromagnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="290"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.phase_deg" data="0"/>
    <numeric name="vibro.magnet.turns" data="4000"/>
    <numeric name="vibro.magnet.resistance_ohm" data="180"/>
    <numeric name="vibro.magnet.gap_m" data="0.0025"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.0012"/>
    <numeric name="vibro.magnet.poles" data="2"/>
    <numeric name="vibro.magnet.iron_path_m" data="0.25"/>
    <numeric name="vibro.magnet.iron_permeability" data="2500"/>
    <text name="vibro.errors.plugin" data="design_errors"/>
    <numeric name="vibro.errors.ex_m" data="0"/>
    <numeric name="vibro.errors.ey_m" data="0"/>
    <numeric name="vibro.errors.ez_m" data="0"/>
    <numeric name="vibro.errors.theta0_rad" data="0"/>
    <numeric name="vibro.errors.psi0_rad" data="0"/>
    <numeric name="vibro.errors.phi0_rad" data="0"/>
    <text name="vibro.errors.spring_sites" data="spring1_base spring2_base spring3_base spring4_base"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.count" data="1"/>
    <text name="vibro.load.shape" data="box"/>
    <numeric name="vibro.load.radius_m" data="0.035"/>
    <numeric name="vibro.load.radius_spread" data="0"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.1"/>
    <numeric name="vibro.load.wall_restitution" data="0.1"/>
    <numeric name="vibro.load.fill_start_m" data="0.1"/>
    <numeric name="vibro.load.fill_length_m" data="0.11"/>
    <numeric name="vibro.load.settle_s" data="0.2"/>
    <numeric name="vibro.load.snapshot_hz" data="2000"/>
    <text name="vibro.load.feed" data="recirculate"/>
    <numeric name="vibro.sim.duration_s" data="1.5"/>
  </custom>

  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1"/>
    <geom name="floor" type="plane" size="1 1 0.01" material="ground" class="machine"/>

    <!-- Reactive mass: housing with the stator, origin at its centre of mass, on rubber mounts;
         springref of mount_z carries the machine's weight, of mount_ry the trough's moment. -->
    <body name="reactive_mass" pos="0 0 0.30">
      <inertial pos="0 0 0" mass="35" diaginertia="0.124 1.079 1.145"/>
      <joint name="mount_x" type="slide" axis="1 0 0" stiffness="17765" damping="180"/>
      <joint name="mount_y" type="slide" axis="0 1 0" stiffness="17765" damping="180"/>
      <joint name="mount_z" type="slide" axis="0 0 1" stiffness="31583" damping="250" springref="0.015670"/>
      <joint name="mount_rx" type="hinge" axis="1 0 0" stiffness="300" damping="2"/>
      <joint name="mount_ry" type="hinge" axis="0 1 0" stiffness="1100" damping="6" springref="-1.8010"/>
      <joint name="mount_rz" type="hinge" axis="0 0 1" stiffness="700" damping="5"/>
      <geom name="housing" class="machine" type="box" size="0.30 0.09 0.05" material="paint"/>
      <site name="spring1_base" class="machine" pos="0.161475 0.07 -0.005079"/>
      <site name="spring2_base" class="machine" pos="0.161475 -0.07 -0.005079"/>
      <site name="spring3_base" class="machine" pos="-0.180269 0.07 -0.001761"/>
      <site name="spring4_base" class="machine" pos="-0.180269 -0.07 -0.001761"/>

      <!-- Stator on the force line through both centres of mass (z axis along the exciter
           axis, 20 deg above horizontal); vibro sets the gap at qpos0. -->
      <body name="stator" pos="0.044635 0 0.016246" euler="0 70 0">
        <site name="stator" class="machine" size="0.006"/>
        <geom name="stator_pole" class="stop" type="box" size="0.03 0.06 0.02" pos="0 0 -0.02"/>
        <geom name="coil" class="machine" type="cylinder" size="0.035 0.012" pos="0 0 -0.025" material="copper"/>
      </body>

      <!-- Trough, origin at its centre of mass 0.25 m up the force line; joints measured from
           there: along / transverse / normal to the exciter axis and three rotations. -->
      <body name="trough" pos="0.234923 0 0.085505">
        <inertial pos="0 0 0" mass="15" diaginertia="0.070 0.83 0.86"/>
        <joint name="spring_axial" type="slide" axis="0.939693 0 0.342020"/>
        <joint name="spring_transverse" type="slide" axis="0 1 0" stiffness="450000" damping="150"/>
        <joint name="spring_normal" type="slide" axis="-0.342020 0 0.939693" stiffness="300000" damping="150"/>
        <joint name="spring_rx" type="hinge" axis="1 0 0" stiffness="6000" damping="3"/>
        <joint name="spring_ry" type="hinge" axis="0 1 0" stiffness="20000" damping="6"/>
        <joint name="spring_rz" type="hinge" axis="0 0 1" stiffness="15000" damping="6"/>
        <include file="../mjcf/trough_800x200.xml"/>
        <geom name="bracket" class="machine" type="box" size="0.02 0.05 0.02" pos="-0.17 0 -0.058" material="steel"/>
        <site name="armature" class="machine" size="0.006" pos="-0.187939 0 -0.068404" euler="0 70 0"/>
        <geom name="armature_plate" class="stop" type="box" size="0.03 0.06 0.006" pos="-0.182301 0 -0.066352" euler="0 70 0"/>
        <site name="spring1_top" class="machine" pos="0.020521 0.07 -0.056382"/>
        <site name="spring2_top" class="machine" pos="0.020521 -0.07 -0.056382"/>
        <site name="spring3_top" class="machine" pos="-0.321223 0.07 -0.053064"/>
        <site name="spring4_top" class="machine" pos="-0.321223 -0.07 -0.053064"/>
      </body>
    </body>
  </worldbody>

  <!-- Main springs along the exciter axis (100 mm, large-displacement law, rest length = qpos0). -->
  <tendon>
    <spatial name="spring1" class="spring" stiffness="285600" damping="49"><site site="spring1_base"/><site site="spring1_top"/></spatial>
    <spatial name="spring2" class="spring" stiffness="285600" damping="49"><site site="spring2_base"/><site site="spring2_top"/></spatial>
    <spatial name="spring3" class="spring" stiffness="285600" damping="49"><site site="spring3_base"/><site site="spring3_top"/></spatial>
    <spatial name="spring4" class="spring" stiffness="285600" damping="49"><site site="spring4_base"/><site site="spring4_top"/></spatial>
  </tendon>

  <contact>
    <pair name="armature_stop" geom1="armature_plate" geom2="stator_pole" condim="1" solref="0.0005 1"/>
  </contact>

  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>

  <sensor>
    <actuatorfrc name="magnet_force" actuator="magnet"/>
    <actuatorpos name="magnet_gap" actuator="magnet"/>
  </sensor>
</mujoco>
