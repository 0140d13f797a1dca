<!--
  The 50 Hz feeder under the feeder controller of em_feeder_controlled.xml, carrying a bed of
  spheres that grows: 1000 spheres r = 5 mm +-10 % (2500 kg/m^3, 1.3 kg) over the whole
  800 x 200 mm trough at the start, fed periodically (what leaves the discharge end re-enters
  at the inlet with its velocity), and from 2 s on 1000 more (1.3 kg) dropped onto the bed
  anywhere along the trough, 1000 a second: the load doubles to 2.6 kg (18 % of the 15 kg
  trough) by 3 s. Native particle engine (Hertz-Mindlin, E = 1e7 Pa, nu = 0.3, mu = 0.5,
  e = 0.3) at 0.1 ms steps.

    vibro run scenes/em_feeder_controlled_loaded.xml                             # controlled
    vibro run scenes/em_feeder_controlled_loaded.xml --set controller.enabled=0  # fixed mains

  The scene's 2 s show the controller lock on the bed. This sparse bed's transport does not
  settle (docs/validation/feeder_controller.md); bench/checks/controller.py compares the two on a deeper one (2500 + 1000
  spheres, 14 s: transport velocity and mass flow before and after the load grows).
-->
<mujoco model="em_feeder_controlled_loaded">
  <include file="em_feeder_50hz.xml"/>
  <custom>
    <numeric name="vibro.sim.timestep_s" data="0.0001"/>
    <text name="vibro.controller.plugin" data="feeder_controller"/>
    <text name="vibro.controller.exciter" data="magnet"/>
    <text name="vibro.controller.accelerometer" data="trough_accelerometer"/>
    <numeric name="vibro.controller.setpoint_double_amplitude_mm" data="0.8"/>
    <numeric name="vibro.controller.start_frequency_hz" data="50"/>
    <numeric name="vibro.controller.start_voltage_v" data="60"/>
    <numeric name="vibro.controller.voltage_max_v" data="230"/>
    <numeric name="vibro.controller.current_max_a" data="1.5"/>
    <numeric name="vibro.controller.gap_min_m" data="0.0004"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.youngs_modulus_pa" data="1e7"/>
    <numeric name="vibro.load.poisson_ratio" data="0.3"/>
    <numeric name="vibro.load.count" data="1000"/>
    <numeric name="vibro.load.radius_m" data="0.005"/>
    <numeric name="vibro.load.radius_spread" data="0.1"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.3"/>
    <numeric name="vibro.load.wall_restitution" data="0.3"/>
    <text name="vibro.load.feed" data="periodic"/>
    <numeric name="vibro.load.hopper_length_m" data="0.1"/>
    <numeric name="vibro.load.inflow_count" data="1000"/>
    <numeric name="vibro.load.inflow_per_s" data="1000"/>
    <numeric name="vibro.load.inflow_from_s" data="2"/>
    <text name="vibro.load.inflow_region" data="trough"/>
  </custom>
</mujoco>
