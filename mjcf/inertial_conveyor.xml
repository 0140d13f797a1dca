<!--
  The machine of scenes/inertial_conveyor.xml (included by the conveyor scenes; a scene adds its
  run settings). Inertial vibratory conveyor on four metal-elastomer isolators, driven by two
  counter-rotating unbalanced vibrators with their own induction motors: the laboratory
  conveyor of seed 001 (Cieplok 2024), Table 1.

  Seed numbers (Table 1): body m_k = 50.92 kg, principal inertias J_xi / J_eta / J_zeta =
  1.77 / 5.76 / 6.26 kg m^2; each vibrator m_w = 4.0 kg with eccentricity e = 0.0211 m,
  J_w = 0.0035 kg m^2 about its shaft and J_wxy = 0.0006 kg m^2 across it; vibrator mounting
  point (xi10, eta10, +-zeta10) = (0.151, 0.132, +-0.099) m; isolator fastening points
  (xi_i, eta_i, zeta_i) = (0.458, -0.199, +-0.198) and (-0.351, -0.101, +-0.198) m; the
  isolators' 6x6 stiffness k11..k66; M_load = 0.0087 N m; damping B = beta K with
  beta = 0.008 s (eq. 33, 43); the lab bench's angles gamma = 7 deg, nu = 23 deg.

  Reading of the geometry (the paper's figures are not available; its text lost its minus
  signs): xi, eta span the vertical working plane and zeta is lateral; the body's principal
  axis xi points gamma = 7 deg above the horizontal towards the discharge end (+x), eta is
  the body's "up", so gravity has the components g sin(gamma), g cos(gamma) of eq. 29-30;
  the vibrators' resultant acts along (cos nu, sin nu) in the xi-eta plane, i.e. at
  gamma + nu = 30 deg to the horizontal (the paper's work direction); their shafts are
  perpendicular to it in the working plane, at zeta = +-0.099 m. With this reading the four
  isolator points lie at one height (-0.142 / -0.143 m below the centre of mass) only for
  gamma = 7 deg, which supports it. Isolator axes: x lateral (k11 = 9.97 kN/m), y along the
  conveyor (k22 = 1.88 kN/m), z vertical (k33 = 5.94 kN/m): the seed's x y z frame.
  With eta10 = 0.132 m the line of the resultant passes 0.0625 m from the centre of mass.

  Changed from the paper: J_wxy = 0.0006 kg m^2 with J_w = 0.0035 kg m^2 violates the triangle
  inequality of a rigid body's principal moments (0.0006 + 0.0006 < 0.0035; MuJoCo refuses
  it); the transverse moment is raised to the smallest admissible 0.00175 kg m^2. It only
  enters through the small rotations of the body.

  Not in the paper, chosen here: the trough's shape (1.5 m x 0.3 m open trough, massless
  geometry; the mass is the table's), the motor: a small 4-pole vibration motor on 50 Hz
  (synchronous speed 25 Hz), breakdown torque 1.2 N m at breakdown slip 0.25; settable as
  motor1.* / motor2.*.
-->
<mujoco model="inertial_conveyor_machine">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <include file="../mjcf/feeder_defaults.xml"/>

  <custom>
    <text name="vibro.isolators.plugin" data="bushing"/>
    <text name="vibro.isolators.sites" data="iso1:iso1_base iso2:iso2_base iso3:iso3_base iso4:iso4_base"/>
    <numeric name="vibro.isolators.stiffness" data="9970 27.19 91.10 7.16 833.02 278.76 1880 132.51 164.23 5.06 6.63 5940 172.65 19.37 1.71 21.42 1.05 0.796 120.50 23.72 120.50"/>
    <numeric name="vibro.isolators.beta_s" data="0.008"/>
    <numeric name="vibro.isolators.linear" data="1"/>

    <text name="vibro.motor1.plugin" data="induction_motor"/>
    <text name="vibro.motor1.actuator" data="motor1"/>
    <numeric name="vibro.motor1.supply_frequency_hz" data="50"/>
    <numeric name="vibro.motor1.pole_pairs" data="2"/>
    <numeric name="vibro.motor1.breakdown_torque_nm" data="1.2"/>
    <numeric name="vibro.motor1.breakdown_slip" data="0.25"/>
    <numeric name="vibro.motor1.direction" data="1"/>
    <numeric name="vibro.motor1.load_torque_nm" data="0.0087"/>

    <text name="vibro.motor2.plugin" data="induction_motor"/>
    <text name="vibro.motor2.actuator" data="motor2"/>
    <numeric name="vibro.motor2.supply_frequency_hz" data="50"/>
    <numeric name="vibro.motor2.pole_pairs" data="2"/>
    <numeric name="vibro.motor2.breakdown_torque_nm" data="1.2"/>
    <numeric name="vibro.motor2.breakdown_slip" data="0.25"/>
    <numeric name="vibro.motor2.direction" data="-1"/>
    <numeric name="vibro.motor2.load_torque_nm" data="0.0087"/>

    <text name="vibro.machine.exciter" data="motor1"/>
  </custom>

  <worldbody>
    <light pos="0 -2 3" dir="0 0.5 -1"/>
    <geom name="floor" type="plane" size="2 2 0.01" material="ground" class="machine"/>
    <!-- Isolator bases: fixed to the floor, frames = the isolators' axes (x lateral, y along, z up). -->
    <site name="iso1_base" class="machine" pos="0.4788 0.198 0.2583" xyaxes="0 1 0 -1 0 0"/>
    <site name="iso2_base" class="machine" pos="0.4788 -0.198 0.2583" xyaxes="0 1 0 -1 0 0"/>
    <site name="iso3_base" class="machine" pos="-0.3361 0.198 0.257" xyaxes="0 1 0 -1 0 0"/>
    <site name="iso4_base" class="machine" pos="-0.3361 -0.198 0.257" xyaxes="0 1 0 -1 0 0"/>

    <!-- Conveyor body; its frame is the principal frame (x = xi, y = zeta, z = eta), tilted by
         gamma = 7 deg about the lateral axis. -->
    <body name="trough" pos="0 0 0.40" euler="0 -7 0">
      <freejoint name="body"/>
      <inertial pos="0 0 0" mass="50.92" diaginertia="1.77 6.26 5.76"/>
      <!-- open trough, horizontal in the world (rotated back by gamma) -->
      <frame euler="0 7 0">
        <geom name="trough_bottom" class="surface" type="box" size="0.75 0.15 0.004" pos="0.05 0 0.05"/>
        <geom name="trough_wall_left" class="surface" type="box" size="0.75 0.004 0.05" pos="0.05 0.154 0.1"/>
        <geom name="trough_wall_right" class="surface" type="box" size="0.75 0.004 0.05" pos="0.05 -0.154 0.1"/>
        <geom name="trough_back_wall" class="surface" type="box" size="0.004 0.15 0.05" pos="-0.704 0 0.1"/>
        <geom name="frame_beam_left" class="machine" type="box" size="0.45 0.02 0.04" pos="0.06 0.198 -0.06" material="paint"/>
        <geom name="frame_beam_right" class="machine" type="box" size="0.45 0.02 0.04" pos="0.06 -0.198 -0.06" material="paint"/>
      </frame>
      <site name="iso1" class="machine" pos="0.458 0.198 -0.199"/>
      <site name="iso2" class="machine" pos="0.458 -0.198 -0.199"/>
      <site name="iso3" class="machine" pos="-0.351 0.198 -0.101"/>
      <site name="iso4" class="machine" pos="-0.351 -0.198 -0.101"/>

      <!-- Vibrators: shafts perpendicular to the work direction (cos nu, 0, sin nu) in the
           working plane, nu = 23 deg; the unbalance's centre of mass at e = 0.0211 m. -->
      <body name="vibrator1" pos="0.151 0.099 0.132" zaxis="-0.390731 0 0.920505">
        <joint name="rotor1" type="hinge" axis="0 0 1" damping="0"/>
        <inertial pos="0.0211 0 0" mass="4.0" diaginertia="0.00175 0.00175 0.0035"/>
        <geom name="vibrator1_housing" class="machine" type="cylinder" size="0.06 0.05" pos="0 0 0" material="paint" contype="0" conaffinity="0"/>
        <geom name="vibrator1_mass" class="machine" type="box" size="0.025 0.02 0.02" pos="0.0211 0 0.06" material="iron"/>
      </body>
      <body name="vibrator2" pos="0.151 -0.099 0.132" zaxis="-0.390731 0 0.920505">
        <joint name="rotor2" type="hinge" axis="0 0 1" damping="0"/>
        <inertial pos="0.0211 0 0" mass="4.0" diaginertia="0.00175 0.00175 0.0035"/>
        <geom name="vibrator2_housing" class="machine" type="cylinder" size="0.06 0.05" pos="0 0 0" material="paint"/>
        <geom name="vibrator2_mass" class="machine" type="box" size="0.025 0.02 0.02" pos="0.0211 0 0.06" material="iron"/>
      </body>
    </body>
  </worldbody>

  <!-- Start at rest on the loaded isolators (static equilibrium with the motors off, from
       vibro.core.modes; the isolators are unstressed at qpos0), unbalances at their lowest point. -->
  <keyframe>
    <key name="rest" qpos="-0.002685415 0.0002877837 0.3754392 0.998002 -0.0005424149 -0.0631799 7.055149e-06 3.139441 3.139441"/>
  </keyframe>

  <actuator>
    <motor name="motor1" joint="rotor1" gear="1"/>
    <motor name="motor2" joint="rotor2" gear="1"/>
  </actuator>
</mujoco>
