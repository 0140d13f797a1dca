<!--
  scenes/amplitude_control_f2.xml with the exciting winding driven by its voltage as printed in
  seed 000 Part III §7 (plugin electromagnet: U1 = 380 V amplitude through the diode, r1 = 0.45 ohm,
  r_dr = 0.1 ohm, 218 turns on 2 x 120 cm^2, delta = 4 mm: L01 = 0.0896 H). The printed voltage
  gives a peak F1 of 7.8 kN; --set magnet.voltage_v=146 gives the section's 2290 N. The flux then
  follows the voltage and hardly the gap: no parametric drive (docs/validation/half_kilowatt_machine.md).
-->
<mujoco model="amplitude_control_f2_voltage">
  <include file="../mjcf/feeder_25_50_machine.xml"/>
  <custom>
    <text name="vibro.magnet.plugin" data="electromagnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="268.7"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.turns" data="218"/>
    <numeric name="vibro.magnet.resistance_ohm" data="0.45"/>
    <numeric name="vibro.magnet.diode_resistance_ohm" data="0.1"/>
    <numeric name="vibro.magnet.gap_m" data="0.004"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.012"/>
    <numeric name="vibro.magnet.poles" data="2"/>
    <text name="vibro.regulator.plugin" data="regulating_magnet"/>
    <text name="vibro.regulator.mode" data="force"/>
    <numeric name="vibro.regulator.force_n" data="1040"/>
    <numeric name="vibro.regulator.voltage_v" data="24"/>
    <numeric name="vibro.regulator.resistance_ohm" data="0.45"/>
    <numeric name="vibro.regulator.rheostat_ohm" data="6"/>
    <numeric name="vibro.regulator.inductance_h" data="0.09"/>
    <numeric name="vibro.regulator.gap_m" data="0.004"/>
    <numeric name="vibro.machine.psi" data="0.06"/>
    <numeric name="vibro.sim.duration_s" data="6"/>
  </custom>
  <actuator>
    <general name="regulator" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>
</mujoco>
