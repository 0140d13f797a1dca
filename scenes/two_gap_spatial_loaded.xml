<!--
  A three-mass machine working in the 25/50 subharmonic mode (seed 000 Part I §1.4.5, Fig. I.14,
  I.17): the loaded spatial machine of em_feeder_spatial_loaded.xml (reactive mass 35 kg, trough
  15 kg, one 0.45 kg block, each free in 6 dof; plugin design_errors) driven by the two-gap
  exciter of seed 000 Part III §4 (plugin two_gap_electromagnet, `parallel` reading, diode):
  50 Hz pulses, the machine vibrates at 25 Hz (python -m bench run design_error_working_modes).

  Design numbers (where each comes from):
    main springs 4 x 73.3 kN/m (damping 17 N s/m each): working mode 26.7 Hz along the exciter
      axis (zeta 0.024, `vibro modes`), the ratio 50 / 26.7 = 1.87 of two_gap_25hz.xml's 47 Hz
      pulses on its 25.0 Hz mode, inside its half-frequency band;
    exciter scaled from two_gap_25hz.xml (reduced mass 100 kg) to mu = 10.5 kg keeping its
      normalized equations: S W^2 and r by 10.5 / 100 -> W = 617.2 turns, r = 1.676 ohm, S and
      the 4 mm gaps as there; 212.1 V RMS (the seed's U0 = 300 V); the mode builds up by 2.2 s
      and runs into the stops (limited tendon "stop" on the force line, 3.8 mm travel each way):
      trough 5.1 mm double amplitude, throw number 2.2;
    spring_rz 40 kN m/rad (15 kN m/rad in the 50 Hz machine): the soft main springs put the
      trough's yaw at 26.4 Hz, beside the working mode; stiffened, nothing out of the vibration
      plane lies below 36.4 Hz (the bench tunes the transverse mode to 25.2 Hz by k_y).
-->
<mujoco model="two_gap_spatial_loaded">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0001" integrator="implicitfast" gravity="0 0 -9.81" cone="elliptic"/>
  <include file="../mjcf/feeder_defaults.xml"/>

  <custom>
    <text name="vibro.magnet.plugin" data="two_gap_electromagnet"/>
    <text name="vibro.magnet.model" data="parallel"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="212.1"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.phase_deg" data="0"/>
    <numeric name="vibro.magnet.turns" data="617.2"/>
    <numeric name="vibro.magnet.resistance_ohm" data="1.676"/>
    <numeric name="vibro.magnet.gap_m" data="0.004"/>
    <numeric name="vibro.magnet.offset_m" data="0.0001"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.01168"/>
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
    <numeric name="vibro.sim.duration_s" data="4"/>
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
      <site name="stop_base" class="machine" pos="-0.002350 0 -0.000855"/>
      <site name="spring1_base" class="machine" pos="0.161475 0.07 -0.005079"/>
      <site name="spring2_base" class="machine" pos="0.161475 -0.07 -0.005079"/>
      <site name="spring3_base" class="machine" pos="-0.180269 0.07 -0.001761"/>
      <site name="spring4_base" class="machine" pos="-0.180269 -0.07 -0.001761"/>

      <!-- Stator on the force line through both centres of mass (z axis along the exciter
           axis, 20 deg above horizontal); vibro sets the gap at qpos0. -->
      <body name="stator" pos="0.044635 0 0.016246" euler="0 70 0">
        <site name="stator" class="machine" size="0.006"/>
        <geom name="stator_pole" class="machine" type="box" size="0.03 0.06 0.02" pos="0 0 -0.02"/>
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
        <joint name="spring_rz" type="hinge" axis="0 0 1" stiffness="40000" damping="6"/>
        <include file="../mjcf/trough_800x200.xml"/>
        <geom name="bracket" class="machine" type="box" size="0.02 0.05 0.02" pos="-0.17 0 -0.058" material="steel"/>
        <site name="armature" class="machine" size="0.006" pos="-0.187939 0 -0.068404" euler="0 70 0"/>
        <geom name="armature_plate" class="machine" type="box" size="0.03 0.06 0.006" pos="-0.182301 0 -0.066352" euler="0 70 0"/>
        <site name="stop_top" class="machine" pos="-0.140954 0 -0.051303"/>
        <site name="spring1_top" class="machine" pos="0.020521 0.07 -0.056382"/>
        <site name="spring2_top" class="machine" pos="0.020521 -0.07 -0.056382"/>
        <site name="spring3_top" class="machine" pos="-0.321223 0.07 -0.053064"/>
        <site name="spring4_top" class="machine" pos="-0.321223 -0.07 -0.053064"/>
      </body>
    </body>
  </worldbody>

  <!-- Main springs along the exciter axis (100 mm, large-displacement law, rest length = qpos0). -->
  <tendon>
    <spatial name="spring1" class="spring" stiffness="73300" damping="17"><site site="spring1_base"/><site site="spring1_top"/></spatial>
    <spatial name="spring2" class="spring" stiffness="73300" damping="17"><site site="spring2_base"/><site site="spring2_top"/></spatial>
    <spatial name="spring3" class="spring" stiffness="73300" damping="17"><site site="spring3_base"/><site site="spring3_top"/></spatial>
    <spatial name="spring4" class="spring" stiffness="73300" damping="17"><site site="spring4_base"/><site site="spring4_top"/></spatial>
    <spatial name="stop" limited="true" range="0.0987 0.1063" solreflimit="0.001"><site site="stop_base"/><site site="stop_top"/></spatial>
  </tendon>


  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>

  <sensor>
    <actuatorfrc name="magnet_force" actuator="magnet"/>
    <actuatorpos name="magnet_gap" actuator="magnet"/>
  </sensor>
</mujoco>
