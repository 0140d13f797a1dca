<!--
  The exciter with an adjustable vibration direction (seed 000 Part I §1.4.6, Fig. I.21) as the
  drive of a feeder: the vibration plane vertical (x along the trough, z up), so that a load
  rides on the working member. The springs' axis is turned by alpha (axis.angle_deg, plugin
  elastic_axis) against the line of the magnet's force, which lies at 20 deg to the horizontal;
  positive alpha turns the springs' axis steeper. Transport against alpha:
  python -m bench run adjustable_transport.

  Design numbers: trough (working member) m1 = 10 kg, 800 x 200 mm, on the exciter housing
  m2 = 30 kg (reduced mass 7.5 kg); longitudinal vibration at 52 Hz, transverse at 48 Hz
  (adjustable_exciter.xml's), damping ratio 0.03; the 50 Hz feeder's electromagnet (2 x 12 cm^2,
  4000 turns, 180 ohm, gap 2.5 mm) through a diode on 220 V: throw number about 1.5 at alpha = 0
  (Gamma = A w^2 sin 20 deg / g). Housing on soft mounts (3 Hz), the vertical one pre-loaded by
  springref for the machine's weight. Load: the cube of em_feeder_spatial_loaded.xml (56 mm,
  0.45 kg, mu = 0.5, e = 0.1), time step 0.1 ms.
  Eight-shaped vibration: --set axis.longitudinal_hz=100 --set axis.transverse_hz=50.
-->
<mujoco model="adjustable_exciter_loaded">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.0001" integrator="implicitfast" gravity="0 0 -9.81" cone="elliptic"/>
  <include file="../mjcf/feeder_defaults.xml"/>
  <custom>
    <text name="vibro.axis.plugin" data="elastic_axis"/>
    <numeric name="vibro.axis.angle_deg" data="20"/>
    <numeric name="vibro.axis.longitudinal_hz" data="52"/>
    <numeric name="vibro.axis.transverse_hz" data="48"/>
    <numeric name="vibro.axis.damping_ratio" data="0.03"/>
    <text name="vibro.magnet.plugin" data="electromagnet"/>
    <text name="vibro.magnet.supply" data="halfwave"/>
    <numeric name="vibro.magnet.voltage_v" data="220"/>
    <numeric name="vibro.magnet.frequency_hz" data="50"/>
    <numeric name="vibro.magnet.turns" data="4000"/>
    <numeric name="vibro.magnet.resistance_ohm" data="180"/>
    <numeric name="vibro.magnet.gap_m" data="0.0025"/>
    <numeric name="vibro.magnet.pole_area_m2" data="0.0012"/>
    <numeric name="vibro.magnet.poles" data="2"/>
    <numeric name="vibro.magnet.iron_path_m" data="0.25"/>
    <numeric name="vibro.magnet.iron_permeability" data="2500"/>
    <text name="vibro.load.plugin" data="bulk_load"/>
    <numeric name="vibro.load.count" data="1"/>
    <text name="vibro.load.shape" data="box"/>
    <numeric name="vibro.load.radius_m" data="0.035"/>
    <numeric name="vibro.load.radius_spread" data="0"/>
    <numeric name="vibro.load.density_kg_m3" data="2500"/>
    <numeric name="vibro.load.friction" data="0.5"/>
    <numeric name="vibro.load.wall_friction" data="0.5"/>
    <numeric name="vibro.load.restitution" data="0.1"/>
    <numeric name="vibro.load.wall_restitution" data="0.1"/>
    <numeric name="vibro.load.fill_start_m" data="0.1"/>
    <numeric name="vibro.load.fill_length_m" data="0.11"/>
    <numeric name="vibro.load.settle_s" data="0.2"/>
    <numeric name="vibro.load.snapshot_hz" data="2000"/>
    <text name="vibro.load.feed" data="recirculate"/>
    <numeric name="vibro.sim.duration_s" data="1.5"/>
  </custom>
  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1"/>
    <body name="reactive_mass" pos="0 0 0.2">
      <inertial pos="0 0 0" mass="30" diaginertia="0.3 0.5 0.5"/>
      <joint name="mount_x" type="slide" axis="1 0 0" stiffness="10660" damping="110"/>
      <joint name="mount_z" type="slide" axis="0 0 1" stiffness="10660" damping="110" springref="0.037224"/>
      <geom name="housing" class="machine" type="box" size="0.15 0.1 0.06" material="paint"/>
      <!-- stator: z axis along the force, 20 deg above horizontal; vibro sets the gap at qpos0 -->
      <body name="stator" pos="-0.190288 0 0.130741" euler="0 70 0">
        <site name="stator" class="machine" size="0.006"/>
        <geom name="stator_pole" class="stop" type="box" size="0.03 0.06 0.02" pos="0 0 -0.02"/>
      </body>
      <body name="trough" pos="0 0 0.2">
        <inertial pos="0 0 0" mass="10" diaginertia="0.05 0.5 0.5"/>
        <joint name="spring_longitudinal" type="slide" axis="0.939693 0 0.342020"/>
        <joint name="spring_transverse" type="slide" axis="-0.342020 0 0.939693"/>
        <include file="../mjcf/trough_800x200.xml"/>
        <site name="armature" class="machine" size="0.006" pos="-0.187939 0 -0.068404" euler="0 70 0"/>
        <geom name="armature_plate" class="stop" type="box" size="0.03 0.06 0.006" pos="-0.182301 0 -0.066352" euler="0 70 0"/>
      </body>
    </body>
  </worldbody>
  <contact>
    <pair name="armature_stop" geom1="armature_plate" geom2="stator_pole" condim="1" solref="0.0005 1"/>
  </contact>
  <actuator>
    <general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/>
  </actuator>
</mujoco>
