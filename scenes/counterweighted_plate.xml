<!--
  A trough whose bottom is a row of counterweighted elastic plates (seed 000 Part I §2.5,
  Fig. I.33, eq. I.65): the frame of scenes/elastic_bottom.xml (open trough 1000 x 300 mm,
  kinematic_drive A = 0.2 mm at 50 Hz along beta = 30 deg, throw number 1.0, the same 400-sphere
  load), its bottom ten steel plates 99.55 x 300 x 3 mm (0.70 kg), 0.5 mm apart, each clamped to the
  frame along its downstream edge by a torsionally elastic hinge and carrying a 2 kg counterweight
  50 mm downstream of and 15 mm below the hinge (under the next plate, not touching the load).
  The hinge's stiffness puts the plate's rotational natural frequency at omega / n (I.65), n = 2:
  25 Hz (K = 192 N m/rad), damping ratio 0.05. The counterweight outweighs the plate on its arm
  (moment 0.065 kg m), so above the plate's frequency the plate swings about the nearly still
  counterweight and its upstream part moves with the frame, with more than the frame's amplitude.

    vibro run scenes/counterweighted_plate.xml                              # as shipped
    vibro run scenes/counterweighted_plate.xml --set plates.multiple=1      # in resonance
    vibro run scenes/counterweighted_plate.xml --set plates.counterweight_kg=0   # a plain plate
    vibro run scenes/counterweighted_plate.xml --set plates.multiple=0.1    # stiff: a rigid bottom
-->
<mujoco model="counterweighted_plate">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0002" integrator="implicitfast" solver="CG" iterations="10" tolerance="1e-6" gravity="0 0 -9.81" cone="elliptic"/>
  <include file="../mjcf/feeder_defaults.xml"/>
  <custom>
    <text name="vibro.trough.plugin" data="open_trough"/>
    <numeric name="vibro.trough.length_m" data="1.0"/>
    <numeric name="vibro.trough.width_m" data="0.3"/>
    <numeric name="vibro.trough.wall_height_m" data="0.08"/>
    <numeric name="vibro.trough.thickness_m" data="0.0017"/>
    <text name="vibro.plates.plugin" data="counterweighted_plates"/>
    <numeric name="vibro.plates.count" data="10"/>
    <numeric name="vibro.plates.gap_m" data="0.0005"/>
    <numeric name="vibro.plates.thickness_m" data="0.003"/>
    <numeric name="vibro.plates.hinge_fraction" data="1"/>
    <numeric name="vibro.plates.counterweight_kg" data="2"/>
    <numeric name="vibro.plates.counterweight_arm_m" data="0.05"/>
    <numeric name="vibro.plates.counterweight_drop_m" data="0.015"/>
    <numeric name="vibro.plates.exciter_hz" data="50"/>
    <numeric name="vibro.plates.multiple" data="2"/>
    <numeric name="vibro.plates.damping_ratio" data="0.05"/>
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
    <numeric name="vibro.sim.duration_s" data="1"/>
  </custom>
  <worldbody>
    <light pos="0.5 -1 1" dir="0 0.7 -1"/>
    <body name="trough" pos="0 0 0.1">
      <geom name="trough_bottom" class="surface" type="box" size="0.5 0.15 0.00085" pos="0.5 0 -0.00085"/>
    </body>
  </worldbody>
</mujoco>
