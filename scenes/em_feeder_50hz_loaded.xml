<!--
  The 50 Hz electromagnetic feeder of em_feeder_50hz.xml carrying a bulk load:
  400 spheres r = 5 mm +-10 % (2500 kg/m^3, 0.53 kg in all), mu = 0.5, e = 0.3, poured
  over the first 200 mm of the 800 x 200 mm trough and recirculated (what leaves the
  discharge end re-enters at the inlet). The load acts back on the trough through its
  contacts, so its mass detunes the machine (docs/validation/loaded_machines.md).
  Engine: the native one (Hertz-Mindlin, E = 1e7 Pa, nu = 0.3) at 0.1 ms steps, under half
  the Rayleigh time; MuJoCo's contacts with --set load.engine=mujoco --set sim.timestep_s=0.0002
  (the settings of the "Loaded feeder" tables).
-->
<mujoco model="em_feeder_50hz_loaded">
  <include file="em_feeder_50hz.xml"/>
  <custom>
    <!-- particle contacts: elliptic cones (the contact mapping's), CG capped at 10 iterations -->
    <text name="vibro.sim.cone" data="elliptic"/>
    <text name="vibro.sim.solver" data="CG"/>
    <numeric name="vibro.sim.iterations" data="10"/>
    <numeric name="vibro.sim.timestep_s" data="0.0001"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.youngs_modulus_pa" data="1e7"/>
    <numeric name="vibro.load.poisson_ratio" data="0.3"/>
    <numeric name="vibro.load.count" data="400"/>
    <numeric name="vibro.load.radius_m" data="0.005"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.3"/>
    <numeric name="vibro.load.wall_restitution" data="0.3"/>
    <numeric name="vibro.load.fill_length_m" data="0.2"/>
    <numeric name="vibro.load.hopper_length_m" data="0.1"/>
    <text name="vibro.load.feed" data="recirculate"/>
  </custom>
</mujoco>
