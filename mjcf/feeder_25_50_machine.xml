<!--
  The mechanical part of the half-kilowatt 25/50 machine of seed 000 Part III (design numbers in
  scenes/em_feeder_25_50.xml): masses, springs, mounts, the stop and the magnet's actuator, without
  the exciter's parameters, so that scenes can drive it with either reading of the magnet.
-->
<mujoco model="feeder_25_50_machine">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0001" integrator="implicitfast" gravity="0 0 -9.81"/>
  <include file="../mjcf/feeder_defaults.xml"/>


  <worldbody>
    <light pos="0 -2 3" dir="0 0.5 -1"/>
    <geom name="floor" type="plane" size="2 2 0.01" material="ground" class="machine"/>

    <!-- Reactive mass on rubber mounts; the mounts' rotations are about the machine's
         total centre of mass, so gravity puts no moment on them at rest. -->
    <body name="reactive_mass" pos="-0.375877 0 0.463192">
      <inertial pos="0 0 0" mass="420" diaginertia="7.0 36.4 40.6"/>
      <joint name="mount_x" type="slide" axis="1 0 0" stiffness="160400" damping="800"/>
      <joint name="mount_y" type="slide" axis="0 1 0" stiffness="160400" damping="800"/>
      <joint name="mount_z" type="slide" axis="0 0 1" stiffness="230900" damping="1000" springref="0.027616"/>
      <joint name="mount_rx" type="hinge" pos="0.266005 0 0.096818" axis="1 0 0" stiffness="9800" damping="60"/>
      <joint name="mount_ry" type="hinge" pos="0.266005 0 0.096818" axis="0 1 0" stiffness="82400" damping="500"/>
      <joint name="mount_rz" type="hinge" pos="0.266005 0 0.096818" axis="0 0 1" stiffness="55000" damping="350"/>
      <geom name="housing" class="machine" type="box" size="0.5 0.2 0.1" material="paint"/>
      <site name="spring1_base" class="machine" pos="0.249399 0.15 0.2504"/>
      <site name="spring2_base" class="machine" pos="0.249399 -0.15 0.2504"/>
      <site name="spring3_base" class="machine" pos="0.352005 0.15 -0.0315074"/>
      <site name="spring4_base" class="machine" pos="0.352005 -0.15 -0.0315074"/>

      <!-- Stator pole face, z along the exciter axis; vibro moves it to set the gap. -->
      <body name="stator" pos="0.375877 0 0.136808" euler="0 70 0">
        <site name="stator" class="machine" size="0.01"/>
        <geom name="stator_pole" class="stop" type="box" size="0.06 0.11 0.04" pos="0 0 -0.04"/>
        <geom name="coil" class="machine" type="cylinder" size="0.07 0.025" pos="0 0 -0.05" material="copper"/>
      </body>

      <!-- Trough (active mass), its centre of mass 0.4 m from the pole face along the axis. -->
      <body name="trough" pos="0.751754 0 0.273616">
        <inertial pos="0 0 0" mass="230" diaginertia="3.34 49.3 52.1"/>
        <joint name="spring_axial" type="slide" axis="0.939693 0 0.342020"/>
        <joint name="spring_transverse" type="slide" axis="0 1 0" stiffness="28.8e6" damping="2000"/>
        <joint name="spring_normal" type="slide" axis="-0.342020 0 0.939693" stiffness="43.2e6" damping="2500"/>
        <joint name="spring_rx" type="hinge" axis="1 0 0" stiffness="1.8e6" damping="60"/>
        <joint name="spring_ry" type="hinge" axis="0 1 0" stiffness="7.7e6" damping="500"/>
        <joint name="spring_rz" type="hinge" axis="0 0 1" stiffness="8.0e6" damping="500"/>
        <geom name="trough_bottom" class="surface" type="box" size="0.80 0.20 0.005" pos="0 0 -0.06"/>
        <geom name="trough_wall_left" class="surface" type="box" size="0.80 0.005 0.06" pos="0 0.205 0"/>
        <geom name="trough_wall_right" class="surface" type="box" size="0.80 0.005 0.06" pos="0 -0.205 0"/>
        <geom name="trough_back_wall" class="surface" type="box" size="0.005 0.20 0.06" pos="-0.805 0 0"/>
        <geom name="bracket" class="machine" type="box" size="0.04 0.1 0.04" pos="-0.33 0 -0.1" material="steel"/>
        <site name="armature" class="machine" size="0.01" pos="-0.372118 0 -0.13544" euler="0 70 0"/>
        <geom name="armature_plate" class="stop" type="box" size="0.06 0.11 0.01" pos="-0.362721 0 -0.13202" euler="0 70 0"/>
        <site name="spring1_top" class="machine" pos="-0.352005 0.15 0.0315074"/>
        <site name="spring2_top" class="machine" pos="-0.352005 -0.15 0.0315074"/>
        <site name="spring3_top" class="machine" pos="-0.249399 0.15 -0.2504"/>
        <site name="spring4_top" class="machine" pos="-0.249399 -0.15 -0.2504"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="spring1" class="spring" stiffness="900000" damping="47.5"><site site="spring1_base"/><site site="spring1_top"/></spatial>
    <spatial name="spring2" class="spring" stiffness="900000" damping="47.5"><site site="spring2_base"/><site site="spring2_top"/></spatial>
    <spatial name="spring3" class="spring" stiffness="900000" damping="47.5"><site site="spring3_base"/><site site="spring3_top"/></spatial>
    <spatial name="spring4" class="spring" stiffness="900000" damping="47.5"><site site="spring4_base"/><site site="spring4_top"/></spatial>
  </tendon>

  <contact>
    <pair name="armature_stop" geom1="armature_plate" geom2="stator_pole" condim="1" solref="0.0005 1"/>
  </contact>

  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>
</mujoco>
