<!--
  The transport study of trough_kinematic.xml on the native particle engine: the same trough
  (300 x 50 mm, 50 mm walls), drive (A = 0.4 mm, 50 Hz, beta = 30 deg, Gamma = 2.0) and bed
  (1000 spheres r = 2 mm +-10 %, 2500 kg/m^3, mu = 0.5, e = 0.5, recirculated), the contacts
  those of LIGGGHTS's `model hertz tangential history` with E = 1e7 Pa, nu = 0.3 (the engine
  vibro.dem, declared below and attached to the trough body; load.engine=dem).

  Time step 1/13500 s: 270 steps a 50 Hz period, 48 % of the Rayleigh time of the smallest
  sphere, where the bed's transport velocity is converged and agrees with LIGGGHTS
  (docs/validation/liggghts.md).

  vibro pours the bed, settles it and measures it (bulk_load); opened in any MuJoCo tool
  (`python -m mujoco.viewer`), the engine pours the same bed (the same radii and centres, from
  the same seed) and lets it fall onto the trough.
-->
<mujoco model="trough_dem">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="7.4074074074e-05" integrator="Euler" gravity="0 0 -9.81"/>
  <include file="../mjcf/feeder_defaults.xml"/>

  <extension>
    <plugin plugin="vibro.dem">
      <instance name="load_engine">
        <config key="count" value="1000"/>
        <config key="radius" value="0.002"/>
        <config key="radius_spread" value="0.1"/>
        <config key="density" value="2500"/>
        <config key="youngs_modulus" value="1e7"/>
        <config key="poisson" value="0.3"/>
        <config key="restitution" value="0.5"/>
        <config key="friction" value="0.5"/>
        <config key="wall_restitution" value="0.5"/>
        <config key="wall_friction" value="0.5"/>
        <config key="fill" value="0 -0.025 0 0.1 0.025 0.05"/>
      </instance>
    </plugin>
  </extension>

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

    <!-- the bed (count, radii, materials, and the pour's region: the fill box, the first 100 mm of
         the bottom) is the engine instance's config above, read by vibro and by MuJoCo's own tools
         alike; here what only vibro does with it: settle, feed, measure -->
    <text name="vibro.load.plugin" data="bulk_load"/>
    <text name="vibro.load.engine" data="dem"/>
    <text name="vibro.load.feed" data="recirculate"/>

    <text name="vibro.machine.exciter" data="drive"/>
    <!-- 6 s: the bed, poured over the first 100 mm, takes about 3.5 s to reach the mass-flow section and
         spread round the loop (the steady window then starts at 3.6 s: load.transport_steady) -->
    <numeric name="vibro.sim.duration_s" data="6"/>
  </custom>

  <worldbody>
    <light pos="0.15 -0.5 0.8" dir="0 0.5 -1"/>
    <body name="trough" pos="0 0 0.1">
      <plugin instance="load_engine"/>
      <geom name="trough_bottom" class="surface" type="box" size="0.15 0.025 0.0025" pos="0.15 0 -0.0025"/>
      <geom name="trough_wall_left" class="surface" type="box" size="0.15 0.0025 0.025" pos="0.15 0.0275 0.025"/>
      <geom name="trough_wall_right" class="surface" type="box" size="0.15 0.0025 0.025" pos="0.15 -0.0275 0.025"/>
      <geom name="trough_back_wall" class="surface" type="box" size="0.0025 0.025 0.025" pos="-0.0025 0 0.025"/>
    </body>
  </worldbody>
</mujoco>
