<!--
  The 50 Hz electromagnetic feeder of mjcf/em_feeder_50hz.xml carrying a bulk load:
  1600 spheres r = 5 mm +-10 % (2500 kg/m^3, 2.1 kg in all, 14 % of the trough's mass),
  mu = 0.5, rolling resistance mu_r = 0.5 (the constant-torque model: round stand-ins for
  angular grains, which do not roll freely), e = 0.3, poured over the whole 800 x 200 mm
  bottom (a bed about 17 mm deep) and recirculated (what leaves the discharge end re-enters
  at the inlet), so the bed is uniform along the trough from the start and the transport
  figures are steady from about 0.3 s; the machine's motion, which
  the load slows, from about 2.1 s (the default run is 3 s). The load acts back on the trough through its contacts:
  it lowers the double amplitude from 0.80 to 0.75 mm (the machine is tuned above its
  supply) and turns the motion at the bed from 20 to 17.7 deg (its friction pulls the trough
  horizontally). Transport against the material-point theory at the bed's motion:
  docs/validation/loaded_machines.md.
  Engine: the native one (Hertz-Mindlin, E = 1e7 Pa, nu = 0.3) at 0.1 ms steps, under half
  the Rayleigh time; MuJoCo's contacts with --set load.engine=mujoco --set sim.timestep_s=0.0002.
-->
<mujoco model="em_feeder_50hz_loaded">
  <include file="../mjcf/em_feeder_50hz.xml"/>
  <custom>
    <!-- particle contacts: elliptic cones (the contact mapping's), CG capped at 10 iterations -->
    <text name="vibro.sim.cone" data="elliptic"/>
    <text name="vibro.sim.solver" data="CG"/>
    <numeric name="vibro.sim.iterations" data="10"/>
    <numeric name="vibro.sim.timestep_s" data="0.0001"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.youngs_modulus_pa" data="1e7"/>
    <numeric name="vibro.load.poisson_ratio" data="0.3"/>
    <numeric name="vibro.load.count" data="1600"/>
    <numeric name="vibro.load.radius_m" data="0.005"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.rolling_friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.3"/>
    <numeric name="vibro.load.wall_restitution" data="0.3"/>
    <numeric name="vibro.load.hopper_length_m" data="0.1"/>
    <text name="vibro.load.feed" data="recirculate"/>
    <numeric name="vibro.sim.duration_s" data="3"/>
  </custom>
</mujoco>
