<!--
  A trough with an elastic bottom (seed 000 Part I ch. 2): a straight open trough 1000 x 300 mm
  (walls 80 mm) moved harmonically by vibro (kinematic_drive: A = 0.2 mm at 50 Hz along
  beta = 30 deg to the bottom, throw number 1.0), whose bottom is a steel plate 1.7 mm thick,
  simply supported along its edges (plugin elastic_bottom: 20 x 4 tiles, the plate's own modes
  as tendons; first mode 50.6 Hz by the book's p_ij, eq. I.48, i.e. in resonance with the frame),
  damping ratio 0.02.
  Load: 400 spheres r = 5 mm +-10 %, 2500 kg/m^3, mu = 0.5, e = 0.3, poured over the first
  300 mm and recirculated.
  The elastic and the rigid bottom side by side: --set bottom.thickness_m=0.01 makes the plate
  stiff (first mode 298 Hz).
-->
<mujoco model="elastic_bottom">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0002" integrator="implicitfast" solver="CG" iterations="10" tolerance="1e-6" gravity="0 0 -9.81" cone="elliptic"/>
  <include file="../mjcf/feeder_defaults.xml"/>
  <custom>
    <text name="vibro.trough.plugin" data="open_trough"/>
    <numeric name="vibro.trough.length_m" data="1.0"/>
    <numeric name="vibro.trough.width_m" data="0.3"/>
    <numeric name="vibro.trough.wall_height_m" data="0.08"/>
    <numeric name="vibro.trough.thickness_m" data="0.0017"/>
    <text name="vibro.bottom.plugin" data="elastic_bottom"/>
    <numeric name="vibro.bottom.length_m" data="1.0"/>
    <numeric name="vibro.bottom.width_m" data="0.3"/>
    <numeric name="vibro.bottom.thickness_m" data="0.0017"/>
    <numeric name="vibro.bottom.tiles_x" data="20"/>
    <numeric name="vibro.bottom.tiles_y" data="4"/>
    <numeric name="vibro.bottom.damping_ratio" data="0.02"/>
    <numeric name="vibro.bottom.max_mode_hz" data="1000"/>
    <text name="vibro.drive.plugin" data="kinematic_drive"/>
    <numeric name="vibro.drive.amplitude_m" data="0.0002"/>
    <numeric name="vibro.drive.frequency_hz" data="50"/>
    <numeric name="vibro.drive.angle_deg" data="30"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.count" data="400"/>
    <numeric name="vibro.load.radius_m" data="0.005"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.3"/>
    <numeric name="vibro.load.wall_restitution" data="0.3"/>
    <numeric name="vibro.load.fill_length_m" data="0.3"/>
    <text name="vibro.load.feed" data="recirculate"/>
    <text name="vibro.machine.exciter" data="drive"/>
    <numeric name="vibro.sim.duration_s" data="4"/>
  </custom>
  <worldbody>
    <light pos="0.5 -1 1" dir="0 0.7 -1"/>
    <body name="trough" pos="0 0 0.1">
      <geom name="trough_bottom" class="surface" type="box" size="0.5 0.15 0.00085" pos="0.5 0 -0.00085"/>
    </body>
  </worldbody>
</mujoco>
