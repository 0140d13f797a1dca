<!--
  Transport study on a kinematically driven trough (no machine): a straight open trough
  300 x 50 mm with 50 mm walls, moved harmonically by vibro (kinematic_drive) with
  amplitude A = 0.4 mm at f = 50 Hz along the vibration angle beta = 30 deg to the bottom,
  tilt alpha = 0: throw number Gamma = A w^2 sin(beta) / (g cos(alpha)) = 2.0 (hopping).

  Load: 1000 glass-like spheres, r = 2 mm +-10 %, 2500 kg/m^3, mu = 0.5, e = 0.5,
  poured over the first 100 mm of the bottom (bed about 3 diameters deep) and
  recirculated: what leaves the discharge end re-enters at the inlet.

  Engine: the native one (vibro.dem, Hertz-Mindlin with E = 1e7 Pa, nu = 0.3, added by vibro:
  scenes/trough_dem.xml is the same study with the engine declared in the MJCF, for MuJoCo's own
  tools), at 1/13500 s steps (48 % of the Rayleigh time of the smallest sphere, where the
  transport agrees with LIGGGHTS: docs/validation/liggghts.md).

  MuJoCo's own contacts with one --set, load.engine=mujoco: binary collisions of 1 ms
  (load.contact_time_s) at this step. Their reference figures (docs/validation/mujoco_contacts.md,
  "A bed on the kinematic trough: convergence") were taken at 4 Euler steps of 0.25 ms a
  collision, where the transport velocity is converged in the step: add --set
  sim.timestep_s=0.00025 for those (3.4 times fewer steps). Euler integration (nothing here needs
  implicit damping); midphase off (the trough is one body with three geoms); CG with 10 iterations.

  The particles and the trough's geoms are written by vibro when the scene is loaded
  (plugins bulk_load and open_trough); the trough body here carries the default geometry.
-->
<mujoco model="trough_kinematic">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="7.4074074074e-05" integrator="Euler" solver="CG" iterations="10" tolerance="1e-6" gravity="0 0 -9.81" cone="elliptic">
    <flag midphase="disable"/>
  </option>
  <include file="../mjcf/feeder_defaults.xml"/>

  <custom>
    <text name="vibro.trough.plugin" data="open_trough"/>
    <numeric name="vibro.trough.length_m" data="0.3"/>
    <numeric name="vibro.trough.width_m" data="0.05"/>
    <numeric name="vibro.trough.wall_height_m" data="0.05"/>

    <text name="vibro.drive.plugin" data="kinematic_drive"/>
    <numeric name="vibro.drive.amplitude_m" data="0.0004"/>
    <numeric name="vibro.drive.frequency_hz" data="50"/>
    <numeric name="vibro.drive.angle_deg" data="30"/>
    <numeric name="vibro.drive.tilt_deg" data="0"/>

    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.count" data="1000"/>
    <numeric name="vibro.load.radius_m" data="0.002"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.5"/>
    <numeric name="vibro.load.wall_restitution" data="0.5"/>
    <numeric name="vibro.load.fill_length_m" data="0.1"/>
    <numeric name="vibro.load.contact_time_s" data="0.001"/>
    <text name="vibro.load.engine" data="dem"/>
    <numeric name="vibro.load.youngs_modulus_pa" data="1e7"/>
    <numeric name="vibro.load.poisson_ratio" data="0.3"/>
    <text name="vibro.load.feed" data="recirculate"/>

    <text name="vibro.machine.exciter" data="drive"/>
    <!-- 6 s: the bed, poured over the first 100 mm, takes about 3.5 s to reach the mass-flow section and
         spread round the loop (the steady window then starts at 3.6 s: load.transport_steady; on
         MuJoCo's contacts at 0.25 ms steps from 2.7 s) -->
    <numeric name="vibro.sim.duration_s" data="6"/>
  </custom>

  <worldbody>
    <light pos="0.15 -0.5 0.8" dir="0 0.5 -1"/>
    <body name="trough" pos="0 0 0.1">
      <geom name="trough_bottom" class="surface" type="box" size="0.15 0.025 0.0025" pos="0.15 0 -0.0025"/>
      <geom name="trough_wall_left" class="surface" type="box" size="0.15 0.0025 0.025" pos="0.15 0.0275 0.025"/>
      <geom name="trough_wall_right" class="surface" type="box" size="0.15 0.0025 0.025" pos="0.15 -0.0275 0.025"/>
      <geom name="trough_back_wall" class="surface" type="box" size="0.0025 0.025 0.025" pos="-0.0025 0 0.025"/>
    </body>
  </worldbody>
</mujoco>
