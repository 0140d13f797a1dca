<!--
  The inertial conveyor of inertial_conveyor.xml (seed 001, the laboratory bench: resultant
  0.0625 m from the centre of mass) carrying a bulk load: 1000 spheres r = 7 mm +-10 %
  (2500 kg/m^3, 3.6 kg in all; mu = 0.5, e = 0.3), spread over the whole 1.5 x 0.3 m bottom
  and fed periodically (what leaves the discharge end re-enters at the inlet). Engine: the
  native one (Hertz-Mindlin, E = 1e7 Pa, nu = 0.3) at 0.25 ms steps, under half the Rayleigh
  time; MuJoCo's contacts with --set load.engine=mujoco --set sim.timestep_s=0.0004 (4 ms
  collisions, a tenth of the 25 Hz period: the settings of the conveyor tables).
  The rotors start at 24.9 Hz (the unloaded machine's steady speed) so that the run skips
  the 13 s run-up; the suspension's transient has died out after about 2 s, and the settled
  bed reaches its transport velocity (about 260 mm/s) after about 5 s. The load acts
  back on the body through its contacts. Study: docs/validation/conveyor_material.md
  (bench/seeds/conveyor_transport.py).
-->
<mujoco model="inertial_conveyor_loaded">
  <include file="../mjcf/inertial_conveyor.xml"/>
  <custom>
    <text name="vibro.sim.cone" data="elliptic"/>
    <text name="vibro.sim.solver" data="CG"/>
    <numeric name="vibro.sim.iterations" data="10"/>
    <numeric name="vibro.sim.timestep_s" data="0.00025"/>
    <numeric name="vibro.load.youngs_modulus_pa" data="1e7"/>
    <numeric name="vibro.load.poisson_ratio" data="0.3"/>
    <numeric name="vibro.sim.duration_s" data="10"/>
    <numeric name="vibro.motor1.initial_speed_hz" data="24.9"/>
    <numeric name="vibro.motor2.initial_speed_hz" data="24.9"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.count" data="1000"/>
    <numeric name="vibro.load.radius_m" data="0.007"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.3"/>
    <numeric name="vibro.load.wall_restitution" data="0.3"/>
    <text name="vibro.load.feed" data="periodic"/>
  </custom>
</mujoco>
