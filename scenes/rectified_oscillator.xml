<!--
  Electromagnetic oscillator fed through a diode (half-wave rectification), with a hardening
  spring: seed 000 Part II section 14, eq. II.103 (x'' + 2h x' + w0^2 (x + eta x^3) =
  force of the rectified magnet) and Fig. II.31 (its frequency response over 7-61 Hz).

  The section prints no numbers for this oscillator (no mass, w0, h, eta or magnet data), so
  this is a chosen, plausible set; what it keeps from the book: one mass on a hardening spring,
  a rectified magnet, light damping (the section's "h < 0.1"), the main resonance inside
  7-61 Hz and an exciting force of the same magnitude at every supply frequency ("the
  magnitude of the amplitude of the exciting force is the same in all cases").

    mass m = 2 kg on a linear spring k = m (2 pi 50 Hz)^2 = 197.39 kN/m: f0 = 50 Hz
    damping c = 37.70 N s/m: zeta = 0.03 (h = zeta w0 = 9.42 1/s)
    cubic spring k3 = 1.0e11 N/m^3 (eta = k3 / k = 5.07e5 1/m^2), hardening: at an amplitude
      of 0.87 mm the backbone frequency is f0 sqrt(1 + 3/4 eta A^2) = 56.6 Hz
    electromagnet: U-core, 2 pole faces of 9 cm^2 (30 x 30 mm), gap 6 mm, ideal iron,
      600 turns (L0 = W^2 mu0 S / (2 delta) = 33.9 mH), coil + series resistance 100 ohm,
      220 V RMS through a diode (supply "halfwave"). The circuit is resistive (omega L0 / r =
      0.13 at 61 Hz), so the current is nearly the half-wave-rectified sine 3.11 A peak and
      the pull F = L0 delta i^2 / (2 (delta - x)^2) (eq. III.28) nearly the half-wave pulse
      27.4 N sin^2(w t) at every supply frequency: mean F0/4, harmonics n = 1, 2, 3, 5 with
      |c_n| / F0 = 4/(3 pi), 1/4, 4/(15 pi), 4/(105 pi) (n = 4, 6: zero). Each n gives a
      resonance where n f_supply = f0, i.e. at f0 / n: 50, 25, 16.7, 10 Hz.
    gravity off (horizontal oscillator); no stop (the 6 mm gap stays open at ~1 mm amplitude)

    vibro sweep scenes/rectified_oscillator.xml --param magnet.frequency_hz=7:61:0.5 \
        --direction both --chunk 1.5 --max-point-time 6 --out afc.csv --plot afc.png
  (bench/seeds/rectified_resonances.py, tests/test_rectified_resonances.py)
-->
<mujoco model="rectified_oscillator">
  <option timestep="0.0002" integrator="implicitfast" gravity="0 0 0"/>
  <custom>
    <text name="vibro.magnet.plugin" data="electromagnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="220"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.turns" data="600"/>
    <numeric name="vibro.magnet.resistance_ohm" data="100"/>
    <numeric name="vibro.magnet.gap_m" data="0.006"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.0009"/>
    <numeric name="vibro.magnet.poles" data="2"/>
    <text name="vibro.hardening.plugin" data="cubic_spring"/>
    <text name="vibro.hardening.actuator" data="spring3"/>
    <numeric name="vibro.hardening.stiffness_n_m3" data="1.0e11"/>
    <numeric name="vibro.sim.duration_s" data="2"/>
  </custom>
  <worldbody>
    <!-- Stator: jointless, fixed; vibro moves it so the gap at qpos0 is vibro.magnet.gap_m. -->
    <body name="stator" pos="0 0 0">
      <site name="stator" size="0.005"/>
      <geom type="box" size="0.03 0.03 0.01" pos="0 0 -0.01" contype="0" conaffinity="0"/>
    </body>
    <!-- The oscillating mass with the armature; its joint carries the linear spring. -->
    <body name="trough" pos="0 0 0.1">
      <joint name="x" type="slide" axis="0 0 1" stiffness="197392.088" damping="37.699112"/>
      <geom type="box" size="0.03 0.03 0.02" pos="0 0 0.02" mass="2" contype="0" conaffinity="0"/>
      <site name="armature" pos="0 0 0" size="0.005"/>
    </body>
  </worldbody>
  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
    <general name="spring3" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>
</mujoco>
