<!--
  The transport study of trough_dem.xml on a trough drawn as one mesh, as a trough from CAD
  comes in: the same drive (A = 0.4 mm, 50 Hz, beta = 30 deg, Gamma = 2.0), bed (1000 spheres
  r = 2 mm +-10 %, 2500 kg/m^3, mu = 0.5, e = 0.5, recirculated) and engine (vibro.dem, Hertz
  as LIGGGHTS, E = 1e7 Pa, nu = 0.3, 1/13500 s steps); the trough (300 x 50 mm, 50 mm walls,
  open at the discharge end) is the shell mesh `trough_shell` of 8 triangles, two-sided walls
  of the engine.

  The box `trough_bottom` does not collide (contype = conaffinity = 0, group 3, hidden): it only
  gives the bulk load its trough frame (x along the bottom from the inlet, z normal to it); the
  normal force on the bottom is then the load's whole force on the trough along that normal.
  The mesh trough needs load.engine=dem (MuJoCo collides a mesh as its convex hull).
-->
<mujoco model="trough_dem_mesh">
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
    <!-- 6 s: the bed, poured over the first 100 mm, takes about 4 s to reach the mass-flow section and
         spread round the loop (the steady window then starts at 3.9 s: load.transport_steady) -->
    <numeric name="vibro.sim.duration_s" data="6"/>
  </custom>

  <asset>
    <mesh name="trough_shell" inertia="shell" vertex="0 -0.025 0  0.3 -0.025 0  0.3 0.025 0  0 0.025 0  0 -0.025 0.05  0.3 -0.025 0.05  0.3 0.025 0.05  0 0.025 0.05"
          face="0 1 2  0 2 3  0 5 1  0 4 5  3 2 6  3 6 7  0 3 7  0 7 4"/>
  </asset>

  <worldbody>
    <light pos="0.15 -0.5 0.8" dir="0 0.5 -1"/>
    <body name="trough" pos="0 0 0.1">
      <plugin instance="load_engine"/>
      <geom name="trough_bottom" type="box" size="0.15 0.025 0.0025" pos="0.15 0 -0.0025" contype="0" conaffinity="0" group="3"/>
      <geom name="trough_shell" class="surface" type="mesh" mesh="trough_shell"/>
    </body>
  </worldbody>
</mujoco>
