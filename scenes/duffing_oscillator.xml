<!--
  Harmonically excited oscillator with a hardening cubic spring, the Duffing reference of
  seed 000 Part II section 14, eq. II.104 (x'' + 2h x' + w0^2 (x + eta x^3) = a sin w t) and
  Fig. II.29 (both stable branches and the jumps, found with continuation).

    mass m = 1 kg on a linear spring k = m (2 pi 10 Hz)^2 = 3948 N/m (f0 = 10 Hz)
    damping c = 2 zeta sqrt(k m) = 2.513 N s/m, zeta = 0.02
    cubic spring k3 = 1.1e6 N/m^3 (eta = k3 / k = 279 1/m^2), hardening
    force 10 N amplitude, harmonic (harmonic_force); gravity off (horizontal oscillator)

  Harmonic balance puts the band of three amplitudes at 10.96-12.42 Hz:
    vibro sweep scenes/duffing_oscillator.xml --param magnet.frequency_hz=10:14:0.25 --chunk 1 --max-point-time 12
  (the up sweep drops near 12.4 Hz, the down sweep jumps up near 11.0 Hz; tests/test_sweep.py).
-->
<mujoco model="duffing_oscillator">
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 0"/>
  <custom>
    <text name="vibro.magnet.plugin" data="harmonic_force"/>
    <numeric name="vibro.magnet.amplitude_n" data="10"/>
    <numeric name="vibro.magnet.frequency_hz" data="14"/>
    <text name="vibro.hardening.plugin" data="cubic_spring"/>
    <text name="vibro.hardening.actuator" data="spring3"/>
    <numeric name="vibro.hardening.stiffness_n_m3" data="1100000"/>
    <numeric name="vibro.sim.duration_s" data="5"/>
  </custom>
  <worldbody>
    <site name="stator" pos="0 0 0"/>
    <body name="trough" pos="0 0 0.1">
      <joint name="x" type="slide" axis="0 0 1" stiffness="3947.8417604" damping="2.5132741"/>
      <geom type="box" size="0.05 0.05 0.05" mass="1" contype="0" conaffinity="0"/>
      <site name="armature" pos="0 0 0"/>
    </body>
  </worldbody>
  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
    <general name="spring3" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>
</mujoco>
