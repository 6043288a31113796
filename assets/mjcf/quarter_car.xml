<!-- The quarter car (Jazar & Marzbani 2024, eq. 5.14, eqs. 3.15-3.16). Topology only: vv_mujoco.build_model
     writes the masses, the suspension tendon and the tire from vv_mujoco.QuarterCar. -->
<mujoco model="quarter_car">
  <include file="common/defaults.xml"/>
  <worldbody>
    <!-- Side view fixed to the road frame (the car does not translate): body heave, pitch and the road pass
         through it. vv_mujoco.build_model sets its height from the body's. -->
    <camera name="side" mode="fixed" pos="0 -2.2 0.25" xyaxes="1 0 0 0 0 1"/>
    <body name="body" pos="0 0 0.8">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="body" type="box" size="0.25 0.25 0.08" material="body"/>
      <site name="cg"/>
      <site name="susp_top" pos="0 0 0"/>
    </body>
    <body name="wheel" pos="0 0 0.3">
      <joint name="wheel" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="susp">
      <site site="susp_top"/>
      <site site="susp_bottom"/>
    </spatial>
  </tendon>
  <actuator>
    <general name="active" class="active" tendon="susp"/>
    <general name="damper_cmd" class="damper_cmd" tendon="susp"/>
    <general name="tire" class="road_element" joint="wheel"/>
  </actuator>
  <sensor>
    <framelinacc name="body_accel" objtype="site" objname="cg"/>
    <tendonpos name="susp_length" tendon="susp"/>
    <actuatorfrc name="tire_force" actuator="tire"/>
    <actuatorfrc name="active_force" actuator="active"/>
  </sensor>
</mujoco>
