<!-- The bicycle car (Jazar and Marzbani 2024, ch. 10): bounce and pitch on a front and a rear corner. Topology only: vv_mujoco.build_model writes the
     inertia, the corner positions, the suspension tendons, the tires and the anti-roll bars from the parameter object. -->
<mujoco model="bicycle_car">
  <include file="common/defaults.xml"/>
  <worldbody>
    <!-- Side view fixed to the road frame (the car does not translate): body heave, pitch and the road pass
         through it. vv_mujoco.build_model sets its height from the body's. -->
    <camera name="side" mode="fixed" pos="0 -5.5 0.25" xyaxes="1 0 0 0 0 1"/>
    <body name="body" pos="0 0 0.8">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <camera name="chase" mode="track" pos="-6 -4 1.8" xyaxes="0.55 -0.83 0 0.25 0.17 0.95"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="body" type="box" size="1.6 0.3 0.1" material="body"/>
      <site name="cg"/>
      <site name="susp_top_front" pos="1.2 0 0"/>
      <site name="susp_top_rear" pos="-1.4 0 0"/>
    </body>
    <body name="wheel_front" pos="1.2 0 0.3">
      <joint name="wheel_front" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_front" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_front" pos="0 0 0"/>
    </body>
    <body name="wheel_rear" pos="-1.4 0 0.3">
      <joint name="wheel_rear" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_rear" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_rear" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="susp_front">
      <site site="susp_top_front"/>
      <site site="susp_bottom_front"/>
    </spatial>
    <spatial name="susp_rear">
      <site site="susp_top_rear"/>
      <site site="susp_bottom_rear"/>
    </spatial>
  </tendon>
  <actuator>
    <general name="active_front" class="active" tendon="susp_front"/>
    <general name="damper_cmd_front" class="damper_cmd" tendon="susp_front"/>
    <general name="tire_front" class="road_element" joint="wheel_front"/>
    <general name="active_rear" class="active" tendon="susp_rear"/>
    <general name="damper_cmd_rear" class="damper_cmd" tendon="susp_rear"/>
    <general name="tire_rear" class="road_element" joint="wheel_rear"/>
  </actuator>
  <sensor>
    <framelinacc name="body_accel" objtype="site" objname="cg"/>
    <frameangacc name="body_angacc" objtype="site" objname="cg"/>
    <tendonpos name="susp_length_front" tendon="susp_front"/>
    <actuatorfrc name="tire_force_front" actuator="tire_front"/>
    <actuatorfrc name="active_force_front" actuator="active_front"/>
    <tendonpos name="susp_length_rear" tendon="susp_rear"/>
    <actuatorfrc name="tire_force_rear" actuator="tire_rear"/>
    <actuatorfrc name="active_force_rear" actuator="active_rear"/>
  </sensor>
</mujoco>
