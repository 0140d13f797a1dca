<!--
  Amplitude control by a constant force component (seed 000 Part III §7, Fig. III.10-III.12,
  Table III.2, eq. III.23-III.28) on the half-kilowatt 25/50 machine (mjcf/feeder_25_50_machine.xml:
  230 / 420 kg, k = 3.6 MN/m, 24.8 Hz as the section states; its printed set m = 180 kg,
  k = 4.6 MN/m gives 36 Hz for two 180 kg masses or 25.4 Hz for one on a fixed base).

  Exciting magnet read as current-driven (plugin current_magnet, eq. III.23): a half-wave
  current whose peak gives the section's F1 = 2290 N at rest (I = 14.3 A with L01 = 0.09 H,
  delta = 4 mm), the pull growing as 1 / (delta - x)^2; a knock of 60 N s along the gap at t = 0
  seeds the subharmonic mode. Regulating magnet (plugin regulating_magnet) pulling the masses
  apart with F2 = 1040 N (--set regulator.force_n=...), or its winding as printed (U2 = 24 V,
  r2 = 0.45 ohm, R1 = 6 ohm, L02 = 0.09 H) with --set regulator.mode=circuit. Damping psi = 0.06
  (Table III.2's first column; --set machine.psi=0.1 / 0.2 / 0.3), read as the absorption
  coefficient 4 pi zeta (machine.psi_reading = decrement | zeta for the others).
  The exciting winding driven by its printed voltage instead: scenes/amplitude_control_f2_voltage.xml.

    vibro run scenes/amplitude_control_f2.xml --set regulator.force_n=1460
    python -m bench run amplitude_control_f2      # Table III.2
-->
<mujoco model="amplitude_control_f2">
  <include file="../mjcf/feeder_25_50_machine.xml"/>
  <custom>
    <text name="vibro.magnet.plugin" data="current_magnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.peak_force_n" data="2290"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.inductance_h" data="0.09"/>
    <numeric name="vibro.magnet.gap_m" data="0.004"/>
    <numeric name="vibro.magnet.start_impulse_n_s" data="60"/>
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
