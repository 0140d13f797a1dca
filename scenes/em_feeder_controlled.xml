<!--
  The 50 Hz electromagnetic feeder (scenes/em_feeder_50hz.xml, the same machine) under a feeder
  controller (plugins/control/feeder_controller.py) that drives its magnet through a frequency
  converter: it searches the resonance from 50 Hz at 60 V, locks the phase of the trough's
  displacement 90 deg behind the pull, and holds the trough's double amplitude along the exciter
  axis at 0.8 mm with a PI loop on the voltage, from an accelerometer at the trough's origin
  (the point whose motion vibro's summary reports). Halfway through the 2 s run a 3 kg load
  (20 % of the 15 kg trough) is put on the trough (plugins/load/added_mass.py); the working mode
  falls from 52.0 to 48.9 Hz, and the controller follows. Run it longer to see the loaded machine
  settle: --set sim.duration_s=3.

    vibro run scenes/em_feeder_controlled.xml                          # the controlled machine
    vibro run scenes/em_feeder_controlled.xml --set controller.enabled=0   # fixed 50 Hz / 230 V mains

  Limits: 230 V, 1.5 A RMS, and an air gap of at least 0.4 mm (the voltage is cut before an
  impact). Gains and limits: --set controller.* (vibro info scenes/em_feeder_controlled.xml).
-->
<mujoco model="em_feeder_controlled">
  <include file="em_feeder_50hz.xml"/>
  <custom>
    <text name="vibro.controller.plugin" data="feeder_controller"/>
    <text name="vibro.controller.exciter" data="magnet"/>
    <text name="vibro.controller.accelerometer" data="trough_accelerometer"/>
    <numeric name="vibro.controller.setpoint_double_amplitude_mm" data="0.8"/>
    <numeric name="vibro.controller.start_frequency_hz" data="50"/>
    <numeric name="vibro.controller.start_voltage_v" data="60"/>
    <numeric name="vibro.controller.voltage_max_v" data="230"/>
    <numeric name="vibro.controller.current_max_a" data="1.5"/>
    <numeric name="vibro.controller.gap_min_m" data="0.0004"/>
    <text name="vibro.load_step.plugin" data="added_mass"/>
    <text name="vibro.load_step.body" data="trough"/>
    <numeric name="vibro.load_step.mass_kg" data="3"/>
    <numeric name="vibro.load_step.at_s" data="1"/>
  </custom>
</mujoco>
