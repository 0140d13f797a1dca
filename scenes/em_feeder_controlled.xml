<!--
  The 50 Hz electromagnetic feeder (scenes/em_feeder_50hz.xml, the same machine) under a feeder
  controller (plugins/control/feeder_controller.py) that drives its magnet through a frequency
  converter: it searches the resonance from 50 Hz at 60 V, locks the phase of the trough's
  displacement 90 deg behind the pull, and holds the trough's double amplitude along the exciter
  axis at 0.8 mm with a PI loop on the voltage, from an accelerometer at the trough's origin
  (the point whose motion vibro's summary reports). Halfway through the run a 3 kg load (20 % of the 15 kg trough) is put on the trough
  (plugins/load/added_mass.py); the working mode falls from 52.0 Hz, and the controller follows.

    vibro run scenes/em_feeder_controlled.xml                          # the controlled machine
    vibro run scenes/em_feeder_controlled.xml --set controller.enabled=0   # fixed 50 Hz / 230 V mains

  Limits: 230 V, 1.5 A RMS, and an air gap of at least 0.4 mm (the voltage is cut before an
  impact). Gains and limits: --set controller.* (vibro info scenes/em_feeder_controlled.xml).
-->
<mujoco model="em_feeder_controlled">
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
    <numeric name="vibro.sim.duration_s" data="4"/>
    <text name="vibro.controller.plugin" data="feeder_controller"/>
    <text name="vibro.controller.exciter" data="magnet"/>
    <text name="vibro.controller.accelerometer" data="trough_accelerometer"/>
    <numeric name="vibro.controller.setpoint_double_amplitude_mm" data="0.8"/>
    <numeric name="vibro.controller.start_frequency_hz" data="50"/>
    <numeric name="vibro.controller.start_voltage_v" data="60"/>
    <numeric name="vibro.controller.voltage_max_v" data="230"/>
    <numeric name="vibro.controller.current_max_a" data="1.5"/>
    <numeric name="vibro.controller.gap_min_m" data="0.0004"/>
    <text name="vibro.load_step.plugin" data="added_mass"/>
    <text name="vibro.load_step.body" data="trough"/>
    <numeric name="vibro.load_step.mass_kg" data="3"/>
    <numeric name="vibro.load_step.at_s" data="2"/>
  </custom>

  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1"/>
    <geom name="floor" type="plane" size="1 1 0.01" material="ground" class="machine"/>

    <!-- Reactive mass: exciter housing with the stator, on rubber mounts. -->
    <body name="reactive_mass" pos="0 0 0.30">
      <inertial pos="0 0 0" mass="35" diaginertia="0.124 1.079 1.145"/>
      <joint name="mount_x" type="slide" axis="1 0 0" stiffness="17765" damping="180"/>
      <joint name="mount_y" type="slide" axis="0 1 0" stiffness="17765" damping="180"/>
      <joint name="mount_z" type="slide" axis="0 0 1" stiffness="31583" damping="250" springref="0.015531"/>
      <joint name="mount_rx" type="hinge" axis="1 0 0" stiffness="300" damping="2"/>
      <joint name="mount_ry" type="hinge" axis="0 1 0" stiffness="1100" damping="6"/>
      <joint name="mount_rz" type="hinge" axis="0 0 1" stiffness="700" damping="5"/>
      <geom name="housing" class="machine" type="box" size="0.30 0.09 0.05" material="paint"/>
      <site name="spring1_base" class="machine" pos="0.1824 0.07 0.0663"/>
      <site name="spring2_base" class="machine" pos="0.1824 -0.07 0.0663"/>
      <site name="spring3_base" class="machine" pos="-0.2576 0.07 0.0663"/>
      <site name="spring4_base" class="machine" pos="-0.2576 -0.07 0.0663"/>

      <!-- Stator: fixed to the housing, z axis along the exciter axis (70 deg about y
           turns z onto (cos 20, 0, sin 20)). Its site is the pole face; vibro moves this
           body so that the gap at qpos0 equals vibro.magnet.gap_m. -->
      <body name="stator" pos="0 0 0.07" euler="0 70 0">
        <site name="stator" class="machine" size="0.006"/>
        <geom name="stator_pole" class="stop" type="box" size="0.03 0.06 0.02" pos="0 0 -0.02"/>
        <geom name="coil" class="machine" type="cylinder" size="0.035 0.012" pos="0 0 -0.025" material="copper"/>
      </body>

      <!-- Trough: the working member, on the main springs. Joints measured from its
           centre of mass: along/transverse/normal to the exciter axis and three rotations. -->
      <body name="trough" pos="0 0 0.16">
        <inertial pos="0 0 -0.02" mass="15" diaginertia="0.070 0.83 0.86"/>
        <joint name="spring_axial" type="slide" axis="0.939693 0 0.342020"/>
        <joint name="spring_transverse" type="slide" axis="0 1 0" stiffness="450000" damping="150"/>
        <joint name="spring_normal" type="slide" axis="-0.342020 0 0.939693" stiffness="670000" damping="150"/>
        <joint name="spring_rx" type="hinge" axis="1 0 0" stiffness="6000" damping="3"/>
        <joint name="spring_ry" type="hinge" axis="0 1 0" stiffness="20000" damping="6"/>
        <joint name="spring_rz" type="hinge" axis="0 0 1" stiffness="15000" damping="6"/>
        <include file="../mjcf/trough_800x200.xml"/>
        <geom name="bracket" class="machine" type="box" size="0.02 0.05 0.025" pos="0.012 0 -0.068" material="steel"/>
        <site name="armature" class="machine" size="0.006" pos="0.002349 0 -0.089145" euler="0 70 0"/>
        <geom name="armature_plate" class="stop" type="box" size="0.03 0.06 0.006" pos="0.007987 0 -0.087093" euler="0 70 0"/>
        <site name="trough_accelerometer" class="machine" size="0.005" pos="0 0 0"/>
        <site name="spring1_top" class="machine" pos="0.2576 0.07 -0.0663"/>
        <site name="spring2_top" class="machine" pos="0.2576 -0.07 -0.0663"/>
        <site name="spring3_top" class="machine" pos="-0.1824 0.07 -0.0663"/>
        <site name="spring4_top" class="machine" pos="-0.1824 -0.07 -0.0663"/>
      </body>
    </body>
  </worldbody>

  <!-- Main springs: each acts along its current direction between its attachment
       points (large-displacement law, seed 000 eq. I.12-I.19); rest length = qpos0. -->
  <tendon>
    <spatial name="spring1" class="spring" stiffness="255000" damping="49"><site site="spring1_base"/><site site="spring1_top"/></spatial>
    <spatial name="spring2" class="spring" stiffness="255000" damping="49"><site site="spring2_base"/><site site="spring2_top"/></spatial>
    <spatial name="spring3" class="spring" stiffness="255000" damping="49"><site site="spring3_base"/><site site="spring3_top"/></spatial>
    <spatial name="spring4" class="spring" stiffness="255000" damping="49"><site site="spring4_base"/><site site="spring4_top"/></spatial>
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
    <accelerometer name="trough_accelerometer" site="trough_accelerometer"/>
  </sensor>
</mujoco>
