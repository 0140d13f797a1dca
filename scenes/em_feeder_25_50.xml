<!--
  Half-kilowatt electromagnetic vibratory feeder for the subharmonic 25/50 mode
  (seed 000 Part III sections 3, 6 and 7): elastic system tuned to 24.8 Hz, fed
  through a diode from 50 Hz, meant to vibrate at 25 Hz (half the pulse frequency).

  Seed numbers used (Part III; U1 read as the amplitude of U1 sin(w t), eq. III.24):
    active mass (trough)  M1 = 230 kg            section 6
    reactive mass         m2 = 420 kg            section 6  (reduced mass 148.6 kg)
    elastic system        k  = 3.6e6 N/m         section 6  -> f0 = 24.77 Hz (seed: 24.8 Hz)
    air gap               delta = 4 mm           section 7
    coil inductance       L01 = 0.09 H           section 7  -> W = 218 turns with 2 pole faces
                                                  of S = 120 cm^2 (section 6): L0 = mu0 W^2 S /
                                                  (2 delta) = 0.0896 H
    coil resistance       r1 = 0.45 ohm          section 7
    diode forward resist. r_dr = 0.1 ohm         section 7 (reverse current neglected, as there)
    supply                U1 = 380 V, 50 Hz      section 7 -> voltage_v = 380 / sqrt(2) = 268.7 V RMS
    damping               psi = 0.08             section 7, read as the absorption coefficient
                                                  psi = 4 pi zeta -> zeta = 0.0064 in the
                                                  working mode: 4 x 47.5 N s/m in the springs
                                                  plus the mounts' share (`vibro modes`: 0.006)
  Not in the seed, chosen here: the geometry (1.6 m x 0.4 m trough), the split of k into
  four springs of 0.9 MN/m, the springs' transverse/normal/bending stiffness (8x and 12x
  the axial one, so that parasitic modes sit at 60-90 Hz, away from 25, 50 and 100 Hz), and
  the rubber suspension (2.5-4.4 Hz, zeta 0.02-0.1). The springs and the magnet lie symmetrically about the
  line through both centres of mass at beta = 20 deg: an ideal machine without the
  eccentricities of seed 000 Part I, so the working mode is a pure translation.
-->
<mujoco model="em_feeder_25_50">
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
    <numeric name="vibro.sim.duration_s" data="10"/>
  </custom>
</mujoco>
