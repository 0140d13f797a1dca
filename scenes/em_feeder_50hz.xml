<!--
  Electromagnetic vibratory feeder, 50 Hz, two-mass resonant system (seed 000 Part II
  section 14, Part III sections 1-3), unloaded: the machine of mjcf/em_feeder_50hz.xml,
  whose header gives its design numbers and where each comes from. Its motion is steady
  from about 0.4 s.
-->
<mujoco model="em_feeder_50hz">
  <include file="../mjcf/em_feeder_50hz.xml"/>
  <custom>
    <numeric name="vibro.sim.duration_s" data="2"/>
  </custom>
</mujoco>
